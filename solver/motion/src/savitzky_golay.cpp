#include "usolver/motion/savitzky_golay.hpp"

#include <Eigen/Dense>
#include <stdexcept>

namespace usolver::motion {

namespace {

// Weights over a window's n samples giving the least-squares polynomial's value at sample e.
Eigen::VectorXd weights(int n, int order, int e) {
  Eigen::MatrixXd A(n, order + 1);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i <= order; ++i) A(k, i) = std::pow(static_cast<double>(k - e), i);
  // The polynomial's value at e is its constant term: row 0 of the pseudo-inverse.
  return A.completeOrthogonalDecomposition().pseudoInverse().row(0).transpose();
}

}  // namespace

void savitzky_golay(const SavitzkyGolay& f, int frames, int channels, std::vector<float>& values) {
  if (f.window < 1 || f.window % 2 == 0) throw std::invalid_argument("Savitzky-Golay: the window must be odd, got " + std::to_string(f.window));
  if (f.order < 0 || f.order >= f.window)
    throw std::invalid_argument("Savitzky-Golay: the order must be below the window, got " + std::to_string(f.order));
  const int n = f.window, half = n / 2;
  if (frames < n) return;
  std::vector<Eigen::VectorXd> w(n);  // by the frame's position in its window
  for (int e = 0; e < n; ++e) w[e] = weights(n, f.order, e);
  const std::vector<float> in = values;
  for (int t = f.causal ? n - 1 : 0; t < frames; ++t) {
    const int start = f.causal ? t - n + 1 : std::clamp(t - half, 0, frames - n);
    const Eigen::VectorXd& c = w[t - start];
    for (int ch = 0; ch < channels; ++ch) {
      double sum = 0;
      for (int k = 0; k < n; ++k) sum += c[k] * in[static_cast<std::size_t>(start + k) * channels + ch];
      values[static_cast<std::size_t>(t) * channels + ch] = static_cast<float>(sum);
    }
  }
}

}  // namespace usolver::motion
