#include "selected_inverse.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>

namespace aquafel::detail {

void takahashi_diagonal(const SupernodalView& f, std::vector<double>& sigma,
                        std::vector<double>& diag) {
  using Stride = Eigen::OuterStride<>;
  using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Stride>;
  using Block = Eigen::Map<Eigen::MatrixXd, 0, Stride>;
  std::vector<int> super_of(f.n);
  for (int s = 0; s < f.nsuper; ++s)
    for (int k = f.super[s]; k < f.super[s + 1]; ++k) super_of[k] = s;
  sigma.assign(static_cast<std::size_t>(f.px[f.nsuper]), 0.0);
  diag.assign(f.n, 0.0);
  Eigen::MatrixXd sbb, y, w;
  for (int s = f.nsuper - 1; s >= 0; --s) {
    const int k1 = f.super[s], nscol = f.super[s + 1] - k1;
    const int nsrow = f.pi[s + 1] - f.pi[s], m = nsrow - nscol;
    const int* below = f.rows + f.pi[s] + nscol;  // rows of B, sorted
    // Gather Sigma_BB (lower) from the later supernodes: column below[a] holds every row
    // below[b], b >= a, so one merge walk down that column finds them.
    sbb.resize(m, m);
    for (int a = 0; a < m; ++a) {
      const int k = below[a], t = super_of[k], c = k - f.super[t];
      const int trows = f.pi[t + 1] - f.pi[t];
      const int* r = f.rows + f.pi[t];
      const double* v = sigma.data() + f.px[t] + static_cast<std::ptrdiff_t>(c) * trows;
      int p = c;
      for (int b = a; b < m; ++b) {
        while (r[p] != below[b]) ++p;
        sbb(b, a) = v[p];
      }
    }
    const ConstBlock ld(f.x + f.px[s], nscol, nscol, Stride(nsrow));
    const ConstBlock lb(f.x + f.px[s] + nscol, m, nscol, Stride(nsrow));
    Block out(sigma.data() + f.px[s], nsrow, nscol, Stride(nsrow));
    // Sigma_BD = -Sigma_BB L_B L_D^-1.
    // Sigma_DD = L_D^-T (L_D^-1 - L_B^T Sigma_BD). (Eigen's products divide by zero sizes.)
    w = Eigen::MatrixXd::Identity(nscol, nscol);
    ld.triangularView<Eigen::Lower>().solveInPlace(w);
    if (m > 0) {
      y.noalias() = -(sbb.selfadjointView<Eigen::Lower>() * lb);
      ld.triangularView<Eigen::Lower>().solveInPlace<Eigen::OnTheRight>(y);
      w.noalias() -= lb.transpose() * y;
      out.bottomRows(m) = y;
    }
    ld.transpose().triangularView<Eigen::Upper>().solveInPlace(w);
    out.topRows(nscol) = w;
    for (int c = 0; c < nscol; ++c) diag[k1 + c] = w(c, c);
  }
}

SigmaLookup::SigmaLookup(const SupernodalView& f, const std::vector<double>& sigma)
    : f_(&f), sigma_(&sigma), super_of_(f.n) {
  for (int s = 0; s < f.nsuper; ++s)
    for (int k = f.super[s]; k < f.super[s + 1]; ++k) super_of_[k] = s;
}

double SigmaLookup::operator()(int i, int j) const {
  const SupernodalView& f = *f_;
  const int col = std::min(i, j), row = std::max(i, j);
  const int s = super_of_[col], k1 = f.super[s], nscol = f.super[s + 1] - k1;
  const int nsrow = f.pi[s + 1] - f.pi[s], c = col - k1;
  const double* v = sigma_->data() + f.px[s] + static_cast<std::ptrdiff_t>(c) * nsrow;
  if (row < k1 + nscol) return v[row - k1];  // the dense diagonal block (both triangles)
  const int* r = f.rows + f.pi[s];
  const int* p = std::lower_bound(r + nscol, r + nsrow, row);
  if (p == r + nsrow || *p != row) throw std::logic_error("SigmaLookup: entry off the pattern");
  return v[p - r];
}

}  // namespace aquafel::detail
