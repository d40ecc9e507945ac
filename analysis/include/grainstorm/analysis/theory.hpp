// The paper's kinetic-theory estimate of the charging rate (Eq. 1-3) and a least-squares fit of
// Eq. 3 to a depth sweep. L is the bed depth in layers; eps the per-layer restitution.
//
// The sign problem of Eq. 2 as printed: int_1^L (V0 eps^l)^2 dl = V0^2 (eps^2 - eps^{2L}) / (2|ln
// eps|) grows with L, so with nu chosen to make V_rms(L_max) = 0 the printed V_rms^2 is negative
// for every L < L_max. Eq. 3 corresponds to the bracket with the opposite sign (the integral from L
// to L_max), V_rms^2 = V0^2 (eps^{2L} - beta) / (2 |ln eps| L) with beta = eps^{2 L_max}, which is
// what we fit, with the root taken as 0 past L_max.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

namespace grainstorm::analysis {

// Eq. 1: collisions per unit volume and time from the cross-section constant C, density n, V_rms.
double eq1_collision_rate(double c, double n, double v_rms);

// Eq. 2 exactly as printed (may be negative: see above).
double eq2_vrms_squared_as_printed(double layers, double v0, double eps, double nu);
// Eq. 2 with the sign that Eq. 3 implies; negative past L_max = ln(beta) / (2 ln eps).
double eq2_vrms_squared_consistent(double layers, double v0, double eps, double beta);

struct Eq3Params {
  double alpha = 1.0;
  double beta = 0.0;
  double eps = 0.7;
};

// Eq. 3: alpha L^{3/2} sqrt(max(0, eps^{2L} - beta)).
double eq3(const Eq3Params& p, double layers);
// Depth where Eq. 3 peaks (in (0, L_max)); nullopt when eps >= 1 (no interior peak).
std::optional<double> eq3_peak(const Eq3Params& p);

struct FitOptions {
  bool fit_eps = true;
  Eq3Params start;   // initial guess; eps is held here when fit_eps is false
  double shift = 0;  // fit y(L) = eq3(L - shift), as for the paper's levitation counts (shift 3)
  int max_iterations = 200;
};

struct FitResult {
  Eq3Params params;
  Eq3Params sigma;             // 1-sigma from the covariance (J^T W J)^{-1}; 0 for a held value
  Eigen::MatrixXd covariance;  // over the fitted parameters, in the order alpha, beta[, eps]
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof() const { return dof > 0 ? chi2 / dof : 0.0; }
  std::optional<double> peak;  // eq3_peak of the fit, shifted
  double peak_sigma = 0.0;     // propagated from the covariance
  bool converged = false;
  int iterations = 0;
  std::string message;
};

// Weighted nonlinear least squares (Levenberg-Marquardt); sigma are the 1-sigma errors of y
// (points with sigma <= 0 get the smallest positive sigma, so an exact point does not dominate).
FitResult fit_eq3(const std::vector<double>& layers, const std::vector<double>& y,
                  const std::vector<double>& sigma, const FitOptions& options = {});

}  // namespace grainstorm::analysis
