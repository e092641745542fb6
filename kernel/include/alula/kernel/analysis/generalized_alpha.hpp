// The generalized-alpha method on the kernel's first-order DAE F(t, y, y') = 0, in the
// form of Arnold and Bruls (2007): every row, the constraints' included, is satisfied
// at the end of the step, and the method's parameters live in an auxiliary sequence w
// (the "acceleration-like" variable) that carries the derivative from step to step:
//
//   F(t_{n+1}, y_{n+1}, y'_{n+1}) = 0
//   (1 - alpha_m) w_{n+1} + alpha_m w_n = (1 - alpha_f) y'_{n+1} + alpha_f y'_n
//   y_{n+1} = y_n + h (1 - gamma) w_n + h gamma w_{n+1}
//
// On y' = lambda y this is, step for step, Jansen, Whiting and Hulbert's (2000)
// first-order generalized-alpha with their alpha_m = 1 - alpha_m and alpha_f = 1 -
// alpha_f here; with (Chung and Hulbert's choice for a given spectral radius rho_inf
// at h -> infinity)
//   alpha_m = (3 rho_inf - 1) / (2 (1 + rho_inf)),  alpha_f = rho_inf / (1 + rho_inf),
//   gamma = 1/2 - alpha_m + alpha_f,
// it is second-order accurate and unconditionally stable, its numerical damping rising
// from none at small h omega to 1 - rho_inf per step at large h omega: the dissipation
// BDF2 spreads over the response's own frequencies goes to the unresolved modes only.
// rho_inf = 1 is the trapezoidal rule (no damping).
//
// Newton works on y_{n+1}; y'_{n+1} follows from it linearly,
//   dy'_{n+1} / dy_{n+1} = c = (1 - alpha_m) / ((1 - alpha_f) gamma h),
// so the iteration matrix is IDA's, dF/dy + c dF/dy', with c in place of IDA's cj.
#pragma once

namespace alula::kernel {

struct GeneralizedAlpha {
  double rho_inf = 1.0, alpha_m = 0.5, alpha_f = 0.5, gamma = 0.5;

  static GeneralizedAlpha from_spectral_radius(double rho_inf) {
    GeneralizedAlpha g;
    g.rho_inf = rho_inf;
    g.alpha_m = (3.0 * rho_inf - 1.0) / (2.0 * (1.0 + rho_inf));
    g.alpha_f = rho_inf / (1.0 + rho_inf);
    g.gamma = 0.5 - g.alpha_m + g.alpha_f;
    return g;
  }

  // dy'_{n+1} / dy_{n+1}: the weight of dF/dy' in the iteration matrix.
  double c(double h) const { return (1.0 - alpha_m) / ((1.0 - alpha_f) * gamma * h); }

  // The y_{n+1} of a differential unknown that goes with a guess yp1 of y'_{n+1} (the
  // predictor).
  double predict(double y, double yp, double w, double h, double yp1) const {
    const double w1 =
        ((1.0 - alpha_f) * yp1 + alpha_f * yp - alpha_m * w) / (1.0 - alpha_m);
    return y + h * ((1.0 - gamma) * w + gamma * w1);
  }

  // w_{n+1} from the accepted y'_{n+1} (the recurrence above).
  double next_w(double yp1, double yp, double w) const {
    return ((1.0 - alpha_f) * yp1 + alpha_f * yp - alpha_m * w) / (1.0 - alpha_m);
  }
};

}  // namespace alula::kernel
