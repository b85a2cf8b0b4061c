#pragma once
/// Keeps vehicles in the water: a "safe" (eroded) area and the projection of any position into it.
#include "aquafel/core/map.hpp"

namespace aquafel {

enum class ProjectionMode {
  /// Authors' code (REFERENCE §1.2-1.3): safe = water eroded by `margin` cells along each row,
  /// minus the `margin` northmost and southmost water rows. An unsafe position moves along its row
  /// to `inset` cells inside the safe run's edge (x only); rows outside the safe band first move to
  /// `inset` rows inside it. The velocity is left as it was.
  kRowShift,
  /// Safe = water cells whose (2*margin+1)^2 neighbourhood is all water; an unsafe position moves
  /// to the centre of the nearest safe cell and the outward velocity component is reflected.
  kNearestSafe,
};

struct ProjectionConfig {
  ProjectionMode mode = ProjectionMode::kRowShift;
  int margin = 2;  ///< cells
  int inset = 2;   ///< cells beyond the safe edge (row shift only)
};

struct Projection {
  Vec2 position;       ///< projected position (== input when already safe)
  bool moved = false;  ///< the input was not safe
};

class WaterKeeper {
 public:
  /// Throws std::invalid_argument if the map has no safe cell for this margin.
  WaterKeeper(const LakeMap& map, ProjectionConfig config);
  const LakeMap& map() const { return *map_; }
  const ProjectionConfig& config() const { return config_; }
  bool is_safe(Cell c) const { return map_->in_bounds(c) && safe_[map_->flat(c)] != 0; }
  bool is_safe(Vec2 p) const { return is_safe(cell_of(p)); }
  int num_safe() const { return num_safe_; }
  /// The safe ones of the given water indices; all of them when none is safe (a region never
  /// becomes empty).
  std::vector<int> safe_subset(const std::vector<int>& water_indices) const;
  Projection project(Vec2 p) const;
  /// New velocity after a projection from `attempted` to `projected` (reflection of the outward
  /// component for kNearestSafe, unchanged for kRowShift).
  Vec2 velocity_after(Vec2 velocity, Vec2 attempted, Vec2 projected) const;
  /// Nearest safe cell centre (Euclidean), used by both modes as the last resort.
  Vec2 nearest_safe(Vec2 p) const;
  /// kNearestSafe motion: the move from `from` toward `attempted`, sliding along the shore (the
  /// safe candidate among the full, x-only and y-only moves and their halves that goes furthest
  /// along the attempted direction); the nearest safe cell if none is safe.
  Vec2 slide(Vec2 from, Vec2 attempted) const;
  /// A path step of at most `max_len` cells from `from` toward `goal` through safe cells
  /// (8-connected breadth-first distances): gets a vehicle out of a bay whose straight line to
  /// its target crosses land. Returns `from` when the goal is unreachable.
  Vec2 path_step(Vec2 from, Vec2 goal, double max_len) const;
  /// Where a vehicle at `from` that wants to go to `to` (safe) ends this step without crossing
  /// land: `to` when the straight segment stays on water (segment_on_water); otherwise the
  /// farthest point of the shortest safe route to `to` (A* on safe cells, 8-connected, no corner
  /// cutting past land) that is in straight sight of `from` and no farther from it than `to` is,
  /// so islands and peninsulas are gone round, never crossed. `from` when `to` is unreachable.
  Vec2 around_land(Vec2 from, Vec2 to) const { return toward(from, to, distance(from, to)); }
  /// A step of at most `reach` cells from `from` toward `goal` (safe) that crosses no land: along
  /// the straight segment when it stays on water, else along the shortest safe route as above.
  Vec2 toward(Vec2 from, Vec2 goal, double reach) const;
  /// An island cell: land not 8-connected through land to the grid's border.
  bool is_island(Cell c) const { return map_->in_bounds(c) && island_[map_->flat(c)] != 0; }
  /// True when the straight segment a -> b passes through an island cell.
  bool crosses_island(Vec2 a, Vec2 b) const;

 private:
  struct Run {
    int first, last;
  };
  const LakeMap* map_;
  ProjectionConfig config_;
  std::vector<std::uint8_t> safe_;
  std::vector<std::vector<Run>> rows_;  ///< safe runs per row (kRowShift)
  int safe_min_y_ = 0, safe_max_y_ = 0;
  int num_safe_ = 0;
  /// Shortest safe route of cells from `s` to `g` (both included; empty when unreachable).
  std::vector<Cell> safe_route(Cell s, Cell g) const;
  void find_islands();
  std::vector<std::uint8_t> island_;  ///< per cell: island land (find_islands)
};

}  // namespace aquafel
