// Student's t distribution: the one source of its CDF and quantiles for the whole
// coordinator — the DB's t95 table, the store's and the analysis statistics, their tests
// (python/dpwsweep/stats.py ports it operation for operation).
#pragma once

namespace dpw::stats {

// z = Φ⁻¹(0.975), used by the views for d.o.f. beyond the t95 table.
inline constexpr double kZ975 = 1.959963984540054;
// The t95 table covers 1..kT95MaxDf degrees of freedom.
inline constexpr int kT95MaxDf = 1000;

// Returns P(T ≤ t) for Student's t with `df` > 0 degrees of freedom (regularized
// incomplete beta by continued fraction; absolute error below 1e-13). NaN for df ≤ 0.
double StudentTCdf(double t, double df);

// Returns the t with StudentTCdf(t, df) = p, for 0 < p < 1 and df > 0 (Newton steps on
// the CDF kept inside a shrinking bracket, to full double precision of the CDF). NaN
// outside that domain.
double StudentTQuantile(double p, double df);

// Returns t such that P(|T_df| <= t) = 0.95 for df >= 1, i.e. StudentTQuantile(0.975,
// df): the values of the t95 table; 0 for df < 1.
double StudentT95(int df);

}  // namespace dpw::stats
