// The inverse-response model g_c(y) = log(y) sum_k a_{c,k} y^k (radiometry.h; Ng, Chang
// and Tsui 2007) and its least-squares fit to a table.
#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <opencv2/core.hpp>

#include "lumicap/radiometry.h"
#include "lumicap/opencv_entries.h"

namespace lumicap {
namespace {

const char* const kChannelNames[3] = {"R", "G", "B"};

bool validTerms(int terms) { return terms >= 1 && terms <= kMaxResponseTerms; }

// sRGB EOTF (IEC 61966-2-1): code value in [0, 1] -> linear.
double srgbDecode(double y) { return y <= 0.04045 ? y / 12.92 : std::pow((y + 0.055) / 1.055, 2.4); }

}  // namespace

double ResponseModel::logInverse(int channel, double y) const {
  // Horner on sum_k a_k y^k, then times log(y).
  const auto& c = a[static_cast<std::size_t>(channel)];
  double p = 0.0;
  for (int k = terms - 1; k >= 0; --k) p = p * y + c[static_cast<std::size_t>(k)];
  return std::log(y) * p;
}

// g'(y) = P(y) / y + log(y) P'(y),  P(y) = sum_k a_k y^k.
double ResponseModel::logInverseSlope(int channel, double y) const {
  const auto& c = a[static_cast<std::size_t>(channel)];
  double p = 0.0, dp = 0.0;
  for (int k = terms - 1; k >= 0; --k) {
    dp = dp * y + p;
    p = p * y + c[static_cast<std::size_t>(k)];
  }
  return p / y + std::log(y) * dp;
}

ResponseTable ResponseModel::inverseTable() const {
  ResponseTable t{};
  for (int c = 0; c < 3; ++c) {
    t[static_cast<std::size_t>(c)][0] = 0.0;
    for (int code = 1; code < kCodeCount; ++code)
      t[static_cast<std::size_t>(c)][static_cast<std::size_t>(code)] = std::exp(logInverse(c, code / 255.0));
  }
  return t;
}

std::string ResponseModel::validate() const {
  if (!validTerms(terms)) return "response model must have 1.." + std::to_string(kMaxResponseTerms) + " terms";
  for (const auto& c : a)
    for (int k = 0; k < terms; ++k)
      if (!std::isfinite(c[static_cast<std::size_t>(k)])) return "response model has a non-finite coefficient";
  return {};
}

std::string ResponseModel::checkMonotonic(int loCode, int hiCode) const {
  if (auto e = validate(); !e.empty()) return e;
  for (int c = 0; c < 3; ++c)
    for (int code = std::max(loCode, 1); code <= std::min(hiCode, kCodeCount - 1); ++code)
      if (!(logInverseSlope(c, code / 255.0) > 0.0))
        return std::string("response is not monotonic: channel ") + kChannelNames[c] + " does not increase at code " +
               std::to_string(code);
  return {};
}

ResponseModel ResponseModel::gamma(double exponent, int terms) {
  ResponseModel m;
  m.terms = terms;
  m.a[0][0] = m.a[1][0] = m.a[2][0] = exponent;
  return m;
}

ResponseModel ResponseModel::srgb(int terms) {
  // Fitted once per K (the options' default member initialiser calls this often).
  static std::once_flag once;
  static std::array<ResponseModel, kMaxResponseTerms + 1> cache;
  std::call_once(once, [] {
    ResponseTable table{};
    for (auto& channel : table)
      for (int code = 0; code < kCodeCount; ++code) channel[static_cast<std::size_t>(code)] = srgbDecode(code / 255.0);
    for (int k = 1; k <= kMaxResponseTerms; ++k) cache[static_cast<std::size_t>(k)] = fromTable(table, k).model;
  });
  if (!validTerms(terms)) return gamma(2.2, terms);  // invalid K: validate() will say so
  return cache[static_cast<std::size_t>(terms)];
}

// Per channel, least squares over the usable codes m:
//   min_a sum_m (sum_k a_k phi_k(y_m) - log T(m))^2,  phi_k(y) = log(y) y^k,  y_m = m / 255,
// solved by SVD of the design matrix (the monomial basis is ill-conditioned for large K,
// and the system is tiny). Code 255 carries no information (phi(1) = 0 for every k).
namespace {
ResponseFit fitTable(const ResponseTable& inverse, int terms, int loCode, int hiCode);
}

ResponseFit ResponseModel::fromTable(const ResponseTable& inverse, int terms, int loCode, int hiCode) {
  countOpenCvEntry();
  try {
    return fitTable(inverse, terms, loCode, hiCode);
  } catch (const std::exception& e) {  // OpenCV's SVD; nothing leaves the API
    ResponseFit fit;
    fit.message = std::string("internal error: ") + e.what();
    return fit;
  }
}

namespace {
ResponseFit fitTable(const ResponseTable& inverse, int terms, int loCode, int hiCode) {
  ResponseFit fit;
  fit.model.terms = terms;
  if (!validTerms(terms)) return fit.message = "response model must have 1.." + std::to_string(kMaxResponseTerms) + " terms", fit;
  if (loCode < 1 || hiCode > 254 || loCode > hiCode) return fit.message = "fit codes must satisfy 1 <= lo <= hi <= 254", fit;
  for (int c = 0; c < 3; ++c) {
    std::vector<int> codes;
    for (int m = loCode; m <= hiCode; ++m) {
      const double v = inverse[static_cast<std::size_t>(c)][static_cast<std::size_t>(m)];
      if (std::isfinite(v) && v > 0.0) codes.push_back(m);
    }
    if (static_cast<int>(codes.size()) < terms + 2)
      return fit.message = std::string("table has too few finite positive codes in channel ") + kChannelNames[c] + " to fit " +
                           std::to_string(terms) + " terms",
             fit;
    cv::Mat design(static_cast<int>(codes.size()), terms, CV_64F), rhs(static_cast<int>(codes.size()), 1, CV_64F), sol;
    for (int r = 0; r < design.rows; ++r) {
      const double y = codes[static_cast<std::size_t>(r)] / 255.0, ly = std::log(y);
      double p = 1.0;
      for (int k = 0; k < terms; ++k, p *= y) design.at<double>(r, k) = ly * p;
      rhs.at<double>(r) = std::log(inverse[static_cast<std::size_t>(c)][static_cast<std::size_t>(codes[static_cast<std::size_t>(r)])]);
    }
    cv::solve(design, rhs, sol, cv::DECOMP_SVD);
    for (int k = 0; k < terms; ++k) fit.model.a[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = sol.at<double>(k);
    double sum2 = 0.0, worst = 0.0;
    for (int r = 0; r < design.rows; ++r) {
      const double d = fit.model.logInverse(c, codes[static_cast<std::size_t>(r)] / 255.0) - rhs.at<double>(r);
      sum2 += d * d;
      worst = std::max(worst, std::abs(d));
    }
    fit.rmsLog[static_cast<std::size_t>(c)] = std::sqrt(sum2 / design.rows);
    fit.maxAbsLog[static_cast<std::size_t>(c)] = worst;
  }
  if (auto e = fit.model.validate(); !e.empty()) return fit.message = e, fit;
  if (auto e = fit.model.checkMonotonic(loCode, hiCode); !e.empty())
    return fit.message = "the fitted model is not monotonic (" + e + "): the table is not a camera response, or use fewer terms", fit;
  fit.ok = true;
  return fit;
}
}  // namespace

}  // namespace lumicap
