// Arrival picking for the wave-speed study (docs/waves.md): the delay between two receiver
// signals sampled at the same uniform rate, and the phase of one frequency of a signal.
#pragma once

#include <complex>
#include <vector>

namespace lsma {

/// Delay of `b` behind `a` in samples (positive when b arrives later): the lag l that
/// maximises the discrete cross-correlation R(l) = sum_n a[n] b[n + l], refined to a
/// fraction of a sample by the parabola through R(l-1), R(l), R(l+1). Only lags in
/// [min_lag, max_lag] are searched (clamped to what the signals allow). Returns NaN when
/// the signals are empty or the maximum lies on the ends of the searched range.
double cross_correlation_delay(const std::vector<double>& a, const std::vector<double>& b,
                               int min_lag, int max_lag);

/// sum_n s[n] exp(-i omega n dt): the discrete-time Fourier transform at one frequency.
std::complex<double> dtft_at(const std::vector<double>& s, double dt, double omega);

/// Phase delay of `b` behind `a` at angular frequency omega [s]: arg(A conj(B)) / omega
/// (A, B their DTFTs at omega) plus the whole number of periods that brings it closest to
/// `reference_delay` (e.g. the cross-correlation delay): the fraction of a period is
/// measured, the integer number of periods is taken from the reference.
double phase_delay(const std::vector<double>& a, const std::vector<double>& b, double dt,
                   double omega, double reference_delay);

}  // namespace lsma
