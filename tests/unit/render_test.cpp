#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "aquafel/render/figures.hpp"

namespace aquafel::render {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 30;
constexpr int kH = 20;

/// A 30x20 field: land border two cells wide, a Gaussian bump centred at `bump`.
Raster bump_field(Vec2 bump) {
  Raster r{kW, kH, std::vector<double>(std::size_t(kW) * kH)};
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const bool land = x < 2 || y < 2 || x >= kW - 2 || y >= kH - 2;
      const double dx = x + 0.5 - bump.x, dy = y + 0.5 - bump.y;
      r.values[std::size_t(y) * kW + x] =
          land ? NAN : std::exp(-(dx * dx + dy * dy) / (2.0 * 4.0 * 4.0));
    }
  }
  return r;
}

std::vector<Track> two_tracks() {
  return {Track{{{3.5, 3.5}, {10.5, 6.5}, {20.5, 8.5}, {26.5, 15.5}}},
          Track{{{26.5, 3.5}, {18.5, 10.5}, {6.5, 16.5}}}};
}

FieldFigure sample_field() {
  FieldFigure f;
  f.title = "Estimated concentration";
  f.colorbar_label = "normalised concentration";
  f.raster = bump_field({12.0, 9.0});
  f.tracks = two_tracks();
  f.labels = {NamedPoint{"inlet", {4.0, 10.0}}};
  return f;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("aquafel_render_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct PngSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

/// Checks the PNG signature and the IHDR chunk, returns the image size from it.
PngSize png_size(const std::string& path) {
  const std::vector<unsigned char> b = read_bytes(path);
  EXPECT_GE(b.size(), 24u) << path;
  if (b.size() < 24) return {};
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(b[std::size_t(i)], signature[i]) << "byte " << i;
  EXPECT_EQ(std::string(b.begin() + 12, b.begin() + 16), "IHDR");
  auto be32 = [&](std::size_t at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
           std::uint32_t(b[at + 2]) << 8 | std::uint32_t(b[at + 3]);
  };
  return {be32(16), be32(20)};
}

TEST_F(RenderTest, FieldFigureIsAPngLargerThanTheMapItShows) {
  const FieldFigure f = sample_field();
  const Status s = write_field_png(path("field.png"), f);
  ASSERT_TRUE(s.ok()) << s.message;
  const PngSize size = png_size(path("field.png"));
  // Map 150x100 px plus colour bar, title and margins, but not absurdly more.
  EXPECT_GT(size.width, std::uint32_t(kW * f.cell_px + 40));
  EXPECT_GT(size.height, std::uint32_t(kH * f.cell_px + 30));
  EXPECT_LT(size.width, 600u);
  EXPECT_LT(size.height, 400u);
}

TEST_F(RenderTest, LakeSizedMapGivesAReasonableImage) {
  FieldFigure f;
  f.title = "Ground truth";
  f.colorbar_label = "normalised concentration";
  f.raster = {100, 150, std::vector<double>(100 * 150, 0.5)};
  f.raster.values[0] = 0.0;
  f.cell_size_m = 100.0;
  ASSERT_TRUE(write_field_png(path("lake.png"), f).ok());
  const PngSize size = png_size(path("lake.png"));
  EXPECT_GE(size.width, 550u);
  EXPECT_LE(size.width, 800u);
  EXPECT_GE(size.height, 750u);
  EXPECT_LE(size.height, 950u);
}

TEST_F(RenderTest, DifferentValuesGiveDifferentFiles) {
  FieldFigure a = sample_field();
  FieldFigure b = sample_field();
  b.raster = bump_field({20.0, 12.0});
  ASSERT_TRUE(write_field_png(path("a.png"), a).ok());
  ASSERT_TRUE(write_field_png(path("b.png"), b).ok());
  ASSERT_TRUE(write_field_png(path("a_again.png"), a).ok());
  EXPECT_NE(read_bytes(path("a.png")), read_bytes(path("b.png")));
  EXPECT_EQ(read_bytes(path("a.png")), read_bytes(path("a_again.png")));
}

TEST_F(RenderTest, ColormapAndTracksChangeTheImage) {
  FieldFigure plain = sample_field();
  plain.tracks.clear();
  FieldFigure magma = plain;
  magma.colormap = Colormap::kMagma;
  ASSERT_TRUE(write_field_png(path("tracks.png"), sample_field()).ok());
  ASSERT_TRUE(write_field_png(path("plain.png"), plain).ok());
  ASSERT_TRUE(write_field_png(path("magma.png"), magma).ok());
  EXPECT_NE(read_bytes(path("tracks.png")), read_bytes(path("plain.png")));
  EXPECT_NE(read_bytes(path("plain.png")), read_bytes(path("magma.png")));
}

TEST_F(RenderTest, SizeMismatchIsRejectedNamingTheSizeAndPath) {
  FieldFigure f = sample_field();
  f.raster.values.pop_back();
  const Status s = write_field_png(path("bad.png"), f);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("size"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("599"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find(path("bad.png")), std::string::npos) << s.message;
  EXPECT_FALSE(fs::exists(path("bad.png")));
}

TEST_F(RenderTest, UnwritablePathIsRejectedNamingThePath) {
  const std::string target = path("no_such_dir/field.png");
  const Status s = write_field_png(target, sample_field());
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find(target), std::string::npos) << s.message;
}

TEST_F(RenderTest, InvertedColourRangeIsRejected) {
  FieldFigure f = sample_field();
  f.vmin = 1.0;
  f.vmax = 0.0;
  EXPECT_FALSE(write_field_png(path("inverted.png"), f).ok());
}

TEST_F(RenderTest, ConstantOrAllLandFieldsStillRender) {
  FieldFigure f = sample_field();
  f.raster.values.assign(f.raster.values.size(), 0.3);
  EXPECT_TRUE(write_field_png(path("constant.png"), f).ok());
  f.raster.values.assign(f.raster.values.size(), NAN);
  EXPECT_TRUE(write_field_png(path("land.png"), f).ok());
}

ZoneFigure sample_zones() {
  ZoneFigure z;
  z.title = "Contamination zones";
  z.width = kW;
  z.height = kH;
  z.zone_of_cell.assign(std::size_t(kW) * kH, -1);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      int& c = z.zone_of_cell[std::size_t(y) * kW + x];
      if (x < 2 || y < 2 || x >= kW - 2 || y >= kH - 2) c = -2;
      else if (x >= 4 && x < 12 && y >= 4 && y < 12) c = 0;
      else if (x >= 16 && x < 26 && y >= 8 && y < 16) c = 1;
    }
  }
  z.priority = {2.5, 0.7};
  z.centres = {{8.0, 8.0}, {21.0, 12.0}};
  z.tracks = two_tracks();
  return z;
}

TEST_F(RenderTest, ZonesFigureIsAPngWiderThanItsMap) {
  const ZoneFigure z = sample_zones();
  const Status s = write_zones_png(path("zones.png"), z);
  ASSERT_TRUE(s.ok()) << s.message;
  const PngSize size = png_size(path("zones.png"));
  EXPECT_GT(size.width, std::uint32_t(kW * z.cell_px + 60));  // legend on the right
  EXPECT_GT(size.height, std::uint32_t(kH * z.cell_px));
}

TEST_F(RenderTest, ZoneIndexWithoutPriorityIsRejected) {
  ZoneFigure z = sample_zones();
  z.priority.pop_back();
  z.centres.pop_back();
  const Status s = write_zones_png(path("zones.png"), z);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("priority"), std::string::npos) << s.message;
}

TEST_F(RenderTest, ZoneGridSizeMismatchIsRejected) {
  ZoneFigure z = sample_zones();
  z.zone_of_cell.resize(10);
  const Status s = write_zones_png(path("zones.png"), z);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("size"), std::string::npos) << s.message;
}

TEST_F(RenderTest, ThreePanelsAreAboutThreeTimesAsWideAsOne) {
  FieldFigure truth = sample_field();
  truth.title = "Ground truth";
  truth.tracks.clear();
  FieldFigure estimate = sample_field();
  estimate.title = "Estimate";
  FieldFigure stddev = sample_field();
  stddev.title = "Std";
  stddev.colorbar_label = "std";
  stddev.colormap = Colormap::kCividis;
  ASSERT_TRUE(write_field_png(path("one.png"), estimate).ok());
  const Status s = write_panels_png(path("three.png"), {truth, estimate, stddev});
  ASSERT_TRUE(s.ok()) << s.message;
  const PngSize one = png_size(path("one.png"));
  const PngSize three = png_size(path("three.png"));
  EXPECT_GT(three.width, 2.5 * one.width);
  EXPECT_LT(three.width, 3.5 * one.width);
  EXPECT_EQ(three.height, one.height);
}

TEST_F(RenderTest, PanelsWithoutAnyPanelOrWithABadOneAreRejected) {
  EXPECT_FALSE(write_panels_png(path("none.png"), {}).ok());
  FieldFigure bad = sample_field();
  bad.raster.width = 29;
  const Status s = write_panels_png(path("bad.png"), {sample_field(), bad});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("panel 1"), std::string::npos) << s.message;
}

}  // namespace
}  // namespace aquafel::render
