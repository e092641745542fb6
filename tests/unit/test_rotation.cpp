// Unit tests of alula/rotation.hpp: exponential map, logarithm, quaternions, tangent
// operators and their derivatives, at angles near 0, moderate, near pi and past 2 pi,
// in double and through alula::ad::Dual (which is exact, so it checks the formulas to
// round-off where finite differences can only check them to truncation).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "alula/autodiff.hpp"
#include "alula/rotation.hpp"

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;
using alula::ad::Dual;
namespace so3 = alula::so3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rotation vectors: each angle along a coordinate axis and along three random axes.
std::vector<Vec3> samples(const std::vector<double>& angles) {
  std::mt19937 gen(20240611u);
  std::normal_distribution<double> nd;
  std::vector<Vec3> out;
  for (double t : angles) {
    out.push_back(t * Vec3::UnitY());
    for (int i = 0; i < 3; ++i) {
      const Vec3 n = Vec3(nd(gen), nd(gen), nd(gen)).normalized();
      out.push_back(t * n);
    }
  }
  return out;
}

// Angles up to pi (where log is the inverse of exp) and beyond (exp, Gamma only).
const std::vector<double> kAngles = {0.0, 1e-9, 1e-5, 0.3, 1.0, 2.5, kPi - 1e-7, kPi};
const std::vector<double> kWide = {0.0, 1e-9,       1e-5, 0.3, 1.0,
                                   2.5, kPi - 1e-7, kPi,  4.0, 7.5};

double max_abs(const Eigen::MatrixXd& m) {
  return m.cwiseAbs().maxCoeff();
}

template <class Derived>
Vec3T<typename Derived::Scalar> vec(const Eigen::MatrixBase<Derived>& v) {
  return v;
}

// Central differences of a 3-vector-valued map, column k = d/d theta_k.
template <class F>
Mat3 central_difference(F&& f, const Vec3& x, double h) {
  Mat3 J;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = h * Vec3::Unit(k);
    J.col(k) = (f(Vec3(x + e)) - f(Vec3(x - e))) / (2 * h);
  }
  return J;
}

// Dual<3> rotation vector at theta with the identity gradient.
Vec3T<Dual<3>> seeded(const Vec3& theta) {
  return alula::ad::variables<3>(theta);
}

TEST(Rotation, SkewAndUnskew) {
  const Vec3 v(0.3, -1.2, 2.0), u(-0.7, 0.4, 1.1);
  EXPECT_LE((so3::skew(v) * u - v.cross(u)).norm(), 4 * kEps);  // one rounding per term
  EXPECT_EQ(so3::unskew(so3::skew(v)), v);
  Mat3 M = so3::skew(v);
  M += Mat3::Identity() * 5.0 + Vec3(1, 2, 3) * Vec3(1, 2, 3).transpose();  // symmetric
  EXPECT_LE((so3::unskew(M) - v).norm(), 4 * kEps);
}

TEST(Rotation, ExpMatchesAngleAxisAndIsOrthogonal) {
  for (const Vec3& th : samples(kWide)) {
    const Mat3 R = so3::exp(th);
    const double t = th.norm();
    const Mat3 ref = t > 0 ? Mat3(Eigen::AngleAxisd(t, th / t).toRotationMatrix())
                           : Mat3(Mat3::Identity());
    // Both are O(1) sums of a few correctly rounded terms: a few ulps apart.
    EXPECT_LE(max_abs(R - ref), 8 * kEps) << "theta = " << th.transpose();
    EXPECT_LE(max_abs(R.transpose() * R - Mat3::Identity()), 8 * kEps);
    EXPECT_NEAR(R.determinant(), 1.0, 8 * kEps);
    EXPECT_LE((R * th - th).norm(), 8 * kEps * (1 + t));  // the axis is fixed
  }
}

// exp(theta + d) exp(theta)^T = [ (Gamma d) x ] to first order: exact with duals.
TEST(Rotation, ExpDerivativeIsTangentExactly) {
  for (const Vec3& th : samples(kWide)) {
    const Mat3T<Dual<3>> R = so3::exp(seeded(th));
    const Mat3 Rv = alula::ad::values(R);
    const Mat3 G = so3::tangent(th);
    for (int k = 0; k < 3; ++k) {
      Mat3 dR;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) dR(i, j) = R(i, j).grad[k];
      const Mat3 W = dR * Rv.transpose();
      // Round-off of O(1 + |theta|) entries: 1e-14 (~45 ulps) covers 7.5 rad.
      EXPECT_LE(max_abs(W + W.transpose()), 1e-14) << th.transpose();
      EXPECT_LE((so3::unskew(W) - G.col(k)).norm(), 1e-14) << th.transpose();
    }
  }
}

TEST(Rotation, TangentMatchesFiniteDifferences) {
  const double h = 1e-5;
  for (const Vec3& th : samples(kWide)) {
    const Mat3 R = so3::exp(th);
    // Left: columns of Gamma are unskew(d exp / d theta_k exp^T).
    Mat3 G_fd, GR_fd;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      const Mat3 dR = (so3::exp(Vec3(th + e)) - so3::exp(Vec3(th - e))) / (2 * h);
      G_fd.col(k) = so3::unskew(dR * R.transpose());
      GR_fd.col(k) = so3::unskew(R.transpose() * dR);
    }
    // Central differences: truncation h^2/6 |d^3 exp| ~ 1e-10 (1 + t)^3 plus round-off
    // eps/h ~ 2e-11, so 1e-9 (1 + t)^2 is a safe bound up to 7.5 rad.
    const double t = th.norm(), tol = 1e-9 * (1 + t) * (1 + t);
    EXPECT_LE(max_abs(so3::tangent(th) - G_fd), tol) << th.transpose();
    EXPECT_LE(max_abs(so3::tangent_right(th) - GR_fd), tol) << th.transpose();
    // The identities between the forms (exact up to round-off of O(1 + t^2) entries).
    EXPECT_LE(max_abs(so3::tangent_right(th) - so3::tangent(th).transpose()), 0.0);
    EXPECT_LE(max_abs(so3::tangent_right(th) - so3::tangent(Vec3(-th))),
              4 * kEps * (1 + t * t));
    EXPECT_LE(max_abs(so3::tangent(th) - R * so3::tangent_right(th)),
              16 * kEps * (1 + t * t));
  }
}

TEST(Rotation, TangentInverseIsTheInverse) {
  for (const Vec3& th : samples(kWide)) {
    const double t = th.norm();
    const Mat3 G = so3::tangent(th), Gi = so3::tangent_inverse(th);
    // Products of entries of size O(1 + e t^2); e grows away from 0 but stays O(1)
    // below 2 pi and at 7.5 rad: 32 eps (1 + t^2) bounds the round-off.
    const double tol = 32 * kEps * (1 + t * t);
    EXPECT_LE(max_abs(Gi * G - Mat3::Identity()), tol) << th.transpose();
    EXPECT_LE(max_abs(G * Gi - Mat3::Identity()), tol) << th.transpose();
    EXPECT_LE(max_abs(so3::tangent_inverse_right(th) * so3::tangent_right(th) -
                      Mat3::Identity()),
              tol);
  }
}

// log(exp(theta)) is theta reduced to |theta| <= pi (modulo 2 pi along its axis).
TEST(Rotation, LogOfExpRoundTripModulo2Pi) {
  for (const Vec3& th : samples(kWide)) {
    const double t = th.norm();
    Vec3 expected = th;
    if (t > 0) expected = (t - 2 * kPi * std::round(t / (2 * kPi))) * (th / t);
    const Vec3 got = so3::log(so3::exp(th));
    // A few ulps of |theta| <= pi from exp, Shepperd and atan2 (measured ~2 eps).
    const double tol = 16 * kEps * (1 + t);
    if (std::abs(std::abs(expected.norm()) - kPi) < 1e-12) {
      // At exactly pi, +theta and -theta are the same rotation: either is right.
      EXPECT_LE(std::min((got - expected).norm(), (got + expected).norm()), tol);
    } else {
      EXPECT_LE((got - expected).norm(), tol) << th.transpose();
    }
    EXPECT_LE(got.norm(), kPi + 4 * kEps);
  }
}

// exp(log(R)) = R for rotations built independently (Eigen's AngleAxis), near the
// identity and near pi.
TEST(Rotation, ExpOfLogNearIdentityAndNearPi) {
  std::mt19937 gen(7u);
  std::normal_distribution<double> nd;
  for (double t :
       {0.0, 1e-12, 1e-9, 1e-5, 1e-3, kPi - 1e-3, kPi - 1e-7, kPi - 1e-12, kPi}) {
    for (int r = 0; r < 4; ++r) {
      const Vec3 n = Vec3(nd(gen), nd(gen), nd(gen)).normalized();
      const Mat3 R = Eigen::AngleAxisd(t, n).toRotationMatrix();
      const Vec3 th = so3::log(R);
      // exp(log(R)) reproduces R to a few ulps of its O(1) entries.
      EXPECT_LE(max_abs(so3::exp(th) - R), 8 * kEps) << "t = " << t;
      // and the angle is recovered to a few ulps (absolute, also near pi).
      EXPECT_NEAR(th.norm(), t, 8 * kEps) << "t = " << t;
    }
  }
}

// d log(exp(delta) R) / d delta = Gamma^{-1}(log R): exact with duals.
TEST(Rotation, LogDerivativeIsTangentInverse) {
  for (const Vec3& th : samples({1e-9, 1e-5, 0.3, 1.0, 2.5, kPi - 1e-3, kPi - 1e-7})) {
    const Mat3 R = so3::exp(th);
    Mat3T<Dual<3>> Rd = R.cast<Dual<3>>();
    for (int k = 0; k < 3; ++k) {
      const Mat3 dR = so3::skew(Vec3::Unit(k)) * R;  // spatial virtual rotation e_k
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rd(i, j).grad[k] = dR(i, j);
    }
    const Vec3T<Dual<3>> l = so3::log(Rd);
    const Mat3 J = alula::ad::jacobian_of(l);
    // Round-off in Shepperd's divisions and atan2: O(1) entries, 1e-14 (~45 ulps);
    // near pi the entries of Gamma^{-1} are still O(1) (e(pi) = 1/pi^2).
    EXPECT_LE(max_abs(J - so3::tangent_inverse(th)), 1e-14) << th.transpose();
  }
}

TEST(Rotation, QuaternionsAgreeWithMatrices) {
  for (const Vec3& th : samples({0.0, 1e-9, 1e-5, 0.3, 1.0, 2.5, kPi - 1e-7})) {
    const Mat3 R = so3::exp(th);
    const auto q = so3::from_rotation_vector(th);
    const auto p = so3::from_matrix(R);
    // Unit, and the same quaternion both ways (s >= 0 below pi): a few ulps.
    EXPECT_NEAR(q.s * q.s + q.v.squaredNorm(), 1.0, 4 * kEps);
    EXPECT_NEAR(p.s, q.s, 8 * kEps);
    EXPECT_LE((p.v - q.v).norm(), 8 * kEps);
    EXPECT_LE(max_abs(so3::to_matrix(q) - R), 8 * kEps);
    EXPECT_LE((so3::to_rotation_vector(q) - th).norm(), 16 * kEps);
    EXPECT_LE(max_abs(so3::to_matrix(so3::conjugate(q)) - R.transpose()), 8 * kEps);
  }
  const Vec3 a(0.4, -1.1, 0.7), b(-2.0, 0.3, 0.9);
  const auto qa = so3::from_rotation_vector(a), qb = so3::from_rotation_vector(b);
  EXPECT_LE(max_abs(so3::to_matrix(so3::compose(qa, qb)) - so3::exp(a) * so3::exp(b)),
            8 * kEps);
  // A quaternion with s < 0 and any norm still gives the minimal rotation vector.
  auto qn = so3::from_rotation_vector(b);
  qn.s *= -3.0;
  qn.v *= -3.0;
  EXPECT_LE(max_abs(so3::exp(so3::to_rotation_vector(qn)) - so3::exp(b)), 8 * kEps);
}

// d (Gamma(theta) b) / d theta and d (Gamma^{-1}(theta) b) / d theta: against duals
// (exact, so round-off only) and against central differences (truncation).
TEST(Rotation, TangentDerivativesMatchDualsAndFiniteDifferences) {
  const Vec3 b(0.7, -1.3, 0.4);
  const double h = 1e-5;
  for (const Vec3& th : samples(kWide)) {
    const double t = th.norm();
    const Mat3 D = so3::d_tangent(th, b), Di = so3::d_tangent_inverse(th, b);
    const Vec3T<Dual<3>> td = seeded(th);
    const Mat3 Dad = alula::ad::jacobian_of(Vec3T<Dual<3>>(so3::tangent(td) * b));
    const Mat3 Diad =
        alula::ad::jacobian_of(Vec3T<Dual<3>>(so3::tangent_inverse(td) * b));
    // Round-off: entries O(|b| (1 + t^2)), a few dozen operations: 64 eps (1 + t^2).
    EXPECT_LE(max_abs(D - Dad), 64 * kEps * (1 + t * t)) << th.transpose();
    EXPECT_LE(max_abs(Di - Diad), 64 * kEps * (1 + t * t)) << th.transpose();
    const Mat3 D_fd = central_difference(
        [&](const Vec3& x) { return Vec3(so3::tangent(x) * b); }, th, h);
    const Mat3 Di_fd = central_difference(
        [&](const Vec3& x) { return Vec3(so3::tangent_inverse(x) * b); }, th, h);
    // Truncation h^2/6 |third derivative| + round-off eps/h: 1e-9 (1 + t)^2 as above.
    EXPECT_LE(max_abs(D - D_fd), 1e-9 * (1 + t) * (1 + t)) << th.transpose();
    EXPECT_LE(max_abs(Di - Di_fd), 1e-9 * (1 + t) * (1 + t)) << th.transpose();
  }
  // Mixed scalar types: a dual b with a double theta.
  const Vec3 th(0.2, 0.5, -0.4);
  const Mat3T<Dual<3>> Dm = so3::d_tangent(th, seeded(b));
  EXPECT_LE(max_abs(alula::ad::values(Dm) - so3::d_tangent(th, b)),
            4 * kEps);  // FMA may round differently
}

// Every coefficient and its s-derivative against 50-digit references, on both sides of
// every series/closed-form threshold. Rows: s, then f, f_s, f_ss, f_sss for
// a = sin t/t, b = (1 - cos t)/t^2, c = (t - sin t)/t^3, e = (1 - t/2 cot(t/2))/t^2.
const double kReference[][17] = {
    {1e-06, 9.9999983333334167e-1, -1.666666500000006e-1, 1.6666665476190509e-2,
     -1.1904761243386258e-3, 4.9999995833333472e-1, -4.1666663888888963e-2,
     2.7777776289682573e-3, -1.4880951719576732e-4, 1.6666665833333353e-1,
     -8.3333329365079448e-3, 3.9682538029100559e-4, -1.6534390933140943e-5,
     8.3333334722222255e-2, 1.3888889550264575e-3, 6.6137571097883848e-5,
     4.9603179613596597e-6},
    {0.09, 9.8506735553779858e-1, -1.6517148006773647e-1, 1.6559791301722827e-2,
     -1.1845359708105641e-3, 4.9626123193771089e-1, -4.1417268542351122e-2,
     2.7644116759334607e-3, -1.4821529932187271e-4, 1.6591827180223796e-1,
     -8.2976859389054685e-3, 3.9533973431233256e-4, -1.6480356960373359e-5,
     8.3458601794527613e-2, 1.3948614201774308e-3, 6.6586031660548321e-5,
     5.0056692424437203e-6},
    {0.9801, 8.4447068545507123e-1, -1.508931868551595e-1, 1.5531179388808738e-2,
     -1.1270806634343126e-3, 4.6047356332865261e-1, -3.90146113673268e-2,
     2.6350671432240081e-3, -1.4244641900587222e-4, 1.5868718961833361e-1,
     -7.9522525897093244e-3, 3.8090581635538284e-4, -1.5954275718636748e-5,
     8.4727147168448848e-2, 1.4561738810111704e-3, 7.125015652978246e-5,
     5.4834250415617311e-6},
    {1.0201, 8.3844737090892593e-1, -1.5027284066982181e-1, 1.5486146728263149e-2,
     -1.124553135185196e-3, 4.5891508540892514e-1, -3.8909322570789308e-2,
     2.6293743815975974e-3, -1.4219172694953219e-4, 1.5836940406928151e-1,
     -7.9370291142630105e-3, 3.8026811122720532e-4, -1.593098568416815e-5,
     8.4785451182365046e-2, 1.4590282800800078e-3, 7.1469948799516704e-5,
     5.5062081684320192e-6},
    {3.9601, 4.5900168911619355e-1, -1.0934507913631715e-1, 1.2440897054475224e-2,
     -9.5097923085497164e-4, 3.5530244353911909e-1, -3.1767278346764555e-2,
     2.2378266016945366e-3, -1.2449970400898906e-4, 1.3661228526648479e-1,
     -6.8854842378141062e-3, 3.3586813998459331e-4, -1.4298929092398748e-5,
     8.9409118694301778e-2, 1.6956195195430091e-3, 9.0480757564327392e-5,
     7.5622491757965337e-6},
    {4.040099999999999, 4.5029381259960258e-1, -1.0835284580799423e-1,
     1.2364994817477466e-2, -9.465794390473278e-4, 3.5276821170222334e-1,
     -3.1588650133021976e-2, 2.2278847954374498e-3, -1.240456863873707e-4,
     1.3606252008623489e-1, -6.8586604980670442e-3, 3.3472591734279416e-4,
     -1.4256655276120565e-5, 8.9545058441054786e-2, 1.702882252058229e-3,
     9.108846678937944e-5, 7.63060984009111e-6},
    {8.940100000000001, 5.0505923774696946e-2, -5.8111080670355637e-2,
     8.3377300099393978e-3, -7.065418571670993e-4, 2.2242836442851823e-1,
     -2.2055167452396476e-2, 1.683962659211321e-3, -9.8771039771844167e-5,
     1.0620620308780695e-1, -5.37970743251768e-3, 2.708789448771224e-4,
     -1.1867314399645181e-5, 9.9156272218529673e-2, 2.2611573385254606e-3,
     1.4178042213752993e-4, 1.3822807973214579e-5},
    {9.060099999999998, 4.3592422641257237e-2, -5.7115627674643946e-2,
     8.2532572324424259e-3, -7.0134282871547546e-4, 2.1979384045968876e-1,
     -2.1853801739391417e-2, 1.6721437557489281e-3, -9.8211129129432508e-5,
     1.0556258511040087e-1, -5.3472872745065652e-3, 2.6945809831797717e-4,
     -1.1813497228337002e-5, 9.9428635914842702e-2, 2.2782710366445287e-3,
     1.434522617317476e-4, 1.4041903910952794e-5},
    {15.920100000000001, -1.8802714993231051e-1, -1.4860198360643758e-2,
     4.3528046321344248e-3, -4.5018322687515292e-4, 1.0434474895100406e-1,
     -1.2459615449473263e-2, 1.0985566496833968e-3, -7.030531422434394e-5,
     7.4624352229716547e-2, -3.7540061852044135e-3, 1.9819019593309099e-4,
     -9.0695008777658456e-6, 1.1940816931117232e-1, 3.730165871999634e-3,
     3.0745716271575794e-4, 3.8989198336653619e-5},
    {16.080099999999998, -1.9034937226111556e-1, -1.4169491106207153e-2,
     4.2811661447745741e-3, -4.4530460540572806e-4, 1.0236522410525799e-1,
     -1.2284743890635991e-2, 1.0873528291595455e-3, -6.9743062237880953e-5,
     7.4026241892843683e-2, -3.7224116010868426e-3, 1.9674361834808934e-4,
     -9.0127704204911653e-6, 1.2000895810088873e-1, 3.7798626347369412e-3,
     3.1378108358770428e-4, 4.0065926602296614e-5},
    {30.25, -1.2828005919461671e-1, 1.3833881545221103e-2, 3.7418818118421566e-4,
     -1.4525424262035751e-4, 9.630751263098843e-3, -2.4387034995175933e-3,
     3.8989579410399134e-4, -3.2482422866772436e-5, 3.7298514353541048e-2,
     -1.690327137149162e-3, 9.938730886327631e-5, -5.0547994700651708e-6,
     2.5322048435221478e-1, 2.3636150598914971e-2, 5.0916014814079901e-3,
     1.6545673859332837e-3},
    {36.0, -4.6569249699820979e-2, 1.3982493560419264e-2, -2.5920633099093475e-4,
     -7.910021007298553e-5, 1.1063809263787217e-3, -6.7752793823025586e-4,
     2.3184174046305955e-4, -2.2920232969017945e-5, 2.9071368047217249e-2,
     -1.1959406002121254e-3, 7.3641320317088486e-5, -3.9395486355077758e-6,
     6.123821570639889e-1, 1.6546225215639467e-1, 9.5044195409148209e-2,
     8.1969947896520076e-2},
    {56.25, 1.2506666356996518e-1, 1.9694991490227612e-3, -6.0837181539600777e-4,
     1.8285417799721407e-5, 1.1615372127377319e-2, 9.0520817169076038e-4,
     -1.4678520335469159e-5, -4.6248950522950472e-6, 1.5554370425422841e-2,
     -3.1153545910125515e-4, 2.1892315263973655e-5, -1.4926642416291977e-6,
     -7.7931913137521745e-2, 7.3370981151932526e-3, -8.4390171513419978e-4,
     1.5177886732539902e-4},
    {144.0, -4.4714409833369581e-2, 3.0853068352981309e-3, 4.5490570870799993e-5,
     -6.1462023333439771e-6, 1.0843475088021382e-3, -1.6278855851032589e-4,
     1.2973823157428592e-5, -1.1233461136726235e-7, 7.2549611793983999e-3,
     -7.1807416768725908e-5, 6.8141849074063766e-7, 2.8485742091125445e-8, kNaN, kNaN,
     kNaN, kNaN},
};

TEST(Rotation, CoefficientsMatchReference) {
  namespace d = alula::so3::detail;
  using D1 = Dual<1>;
  // Error allowed: 8 eps of |f| + |s f_s|, the error that rounding s alone causes
  // (the function's own conditioning); the implementation measured <= 3.3 eps.
  auto check = [](const D1& got, double f, double fs, double fss, double s,
                  const char* what) {
    EXPECT_LE(std::abs(got.val - f), 8 * kEps * (std::abs(f) + std::abs(s * fs)))
        << what << " at s = " << s;
    EXPECT_LE(std::abs(got.grad[0] - fs), 8 * kEps * (std::abs(fs) + std::abs(s * fss)))
        << what << "_s at s = " << s;
  };
  for (const auto& row : kReference) {
    const double s = row[0];
    const D1 x = D1::variable(s, 0);
    const double* a = row + 1;
    const double* b = row + 5;
    const double* c = row + 9;
    const double* e = row + 13;
    check(d::coef_a(x), a[0], a[1], a[2], s, "a");
    check(d::coef_b(x), b[0], b[1], b[2], s, "b");
    check(d::coef_c(x), c[0], c[1], c[2], s, "c");
    check(d::coef_b_ds(x), b[1], b[2], b[3], s, "b_s");
    check(d::coef_c_ds(x), c[1], c[2], c[3], s, "c_s");
    if (!std::isnan(e[0])) {
      check(d::coef_e(x), e[0], e[1], e[2], s, "e");
      check(d::coef_e_ds(x), e[1], e[2], e[3], s, "e_s");
    }
  }
}

// At theta = 0 exactly nothing takes sqrt(0): first and second derivatives through
// nested duals are the Taylor coefficients of exp, with no NaN.
TEST(Rotation, SmoothAtZeroForNestedDuals) {
  using D3 = Dual<3>;
  using H = Dual<3, D3>;
  Vec3T<H> th;
  for (int i = 0; i < 3; ++i) {
    th[i] = H(D3::variable(0.0, i));
    th[i].grad[i] = D3(1.0);
  }
  const Mat3T<H> R = so3::exp(th);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      // exp(theta) = I + [theta x] + [theta x]^2 / 2 + ...:
      // d/dtheta_i = [e_i x], d2/dtheta_i dtheta_j = ([e_i x][e_j x] + [e_j x][e_i x])/2.
      const Mat3 Ei = so3::skew(Vec3::Unit(i)), Ej = so3::skew(Vec3::Unit(j));
      const Mat3 second = 0.5 * (Ei * Ej + Ej * Ei);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          EXPECT_EQ(R(r, c).grad[i].val, Ei(r, c));
          EXPECT_NEAR(R(r, c).grad[i].grad[j], second(r, c), 4 * kEps);
        }
    }
  // Gamma and Gamma^{-1} at 0: first derivatives -1/2 [b x] and +1/2 [b x].
  const Vec3 b(1.0, -2.0, 0.5);
  const Vec3T<D3> z = seeded(Vec3::Zero());
  EXPECT_LE(max_abs(alula::ad::jacobian_of(Vec3T<D3>(so3::tangent(z) * b)) +
                    0.5 * so3::skew(b)),
            0.0);
  EXPECT_LE(max_abs(alula::ad::jacobian_of(Vec3T<D3>(so3::tangent_inverse(z) * b)) -
                    0.5 * so3::skew(b)),
            0.0);
  // log at the identity: d log / d delta = I.
  Mat3T<D3> I = Mat3::Identity().cast<D3>();
  for (int k = 0; k < 3; ++k) {
    const Mat3 E = so3::skew(Vec3::Unit(k));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c).grad[k] = E(r, c);
  }
  EXPECT_LE(max_abs(alula::ad::jacobian_of(so3::log(I)) - Mat3::Identity()), 0.0);
}

}  // namespace
