// The two-sided 95% quantile of Student's t distribution, as stored in the t95 table.
#pragma once

namespace dpw::store {

// z = Φ⁻¹(0.975), used for d.o.f. beyond the t95 table.
inline constexpr double kZ975 = 1.959963984540054;
// The t95 table covers 1..kT95MaxDf degrees of freedom.
inline constexpr int kT95MaxDf = 1000;

// Returns t such that P(|T_df| <= t) = 0.95, for df >= 1: tabulated (17 digits) for
// df <= 30, else the Cornish–Fisher expansion in z to four correction terms (error below
// 3e-8 at df = 31, decreasing as df⁻⁵).
double StudentT95(int df);

}  // namespace dpw::store
