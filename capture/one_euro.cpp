#include "capture/one_euro.h"

#include <cmath>
#include <numbers>

namespace oris::capture {
namespace {

double alpha(double cutoff_hz, double dt) {
    const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff_hz);
    return 1.0 / (1.0 + tau / dt);
}

std::vector<double> one_pass(const std::vector<double>& x, double dt, const OneEuroParams& p, bool reverse) {
    const std::size_t n = x.size();
    std::vector<double> y(n);
    auto at = [&](std::size_t i) { return reverse ? n - 1 - i : i; };
    double prev = x[at(0)], dprev = 0.0;
    y[at(0)] = prev;
    for (std::size_t i = 1; i < n; ++i) {
        const double v = x[at(i)];
        const double ad = alpha(p.derivative_cutoff_hz, dt);
        const double d = ad * ((v - prev) / dt) + (1.0 - ad) * dprev;
        const double a = alpha(p.min_cutoff_hz + p.beta * std::abs(d), dt);
        const double out = a * v + (1.0 - a) * prev;
        y[at(i)] = out;
        prev = out;
        dprev = d;
    }
    return y;
}

}  // namespace

std::vector<double> smooth_series(const std::vector<double>& x, double rate_hz, const OneEuroParams& p) {
    if (x.size() < 2) return x;
    const double dt = 1.0 / rate_hz;
    const auto f = one_pass(x, dt, p, false);
    const auto b = one_pass(x, dt, p, true);
    std::vector<double> y(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = 0.5 * (f[i] + b[i]);
    return y;
}

}  // namespace oris::capture
