#pragma once
/// Takahashi selected inversion (Takahashi, Fagan & Chen 1973; Rue & Martino 2007 Eq. 2.4):
/// the entries of Sigma = (L L^T)^-1 on the pattern of the Cholesky factor L, supernode by
/// supernode from the last one, with dense blocks:
///   Sigma_BD = -Sigma_BB L_B L_D^-1,   Sigma_DD = L_D^-T (L_D^-1 - L_B^T Sigma_BD),
/// D the supernode's diagonal block, B its rows below. Every Sigma_BB entry lies on the pattern
/// (filled-graph property), so the recursion never leaves it. A simplicial factor is the case of
/// one column per supernode. Private to the core (no CHOLMOD types: plain arrays).
#include <vector>

namespace aquafel::detail {

/// A lower-triangular factor in CHOLMOD's supernodal layout: supernode s holds columns
/// super[s]..super[s+1]-1, row indices rows[pi[s]..pi[s+1]) (sorted, the first nscol are the
/// columns themselves) and a column-major nsrow x nscol block of values at x[px[s]].
struct SupernodalView {
  int n = 0;
  int nsuper = 0;
  const int* super = nullptr;
  const int* pi = nullptr;
  const int* px = nullptr;
  const int* rows = nullptr;
  const double* x = nullptr;
};

/// diag((L L^T)^-1) in the factor's (permuted) order; `sigma` is workspace the size of x.
void takahashi_diagonal(const SupernodalView& f, std::vector<double>& sigma,
                        std::vector<double>& diag);

/// Reads Sigma(i, j) (factor order) from takahashi_diagonal's `sigma` for a pair on the factor's
/// pattern; throws std::logic_error off the pattern.
class SigmaLookup {
 public:
  SigmaLookup(const SupernodalView& f, const std::vector<double>& sigma);
  double operator()(int i, int j) const;

 private:
  const SupernodalView* f_;
  const std::vector<double>* sigma_;
  std::vector<int> super_of_;
};

}  // namespace aquafel::detail
