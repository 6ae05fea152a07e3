#include "evorof/search/cma_es.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>

#include "evorof/common/error.h"

namespace evorof::search {
namespace {

constexpr double kSigmaMax = 1e32;

Error StateError(const std::string& what) { return Error("cma-es state: " + what); }

std::vector<double> Values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd Vector(const nlohmann::json& j, const char* key, std::size_t n) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != n)
    throw StateError(std::string("'") + key + "' is not " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (!(*it)[k].is_number() || !std::isfinite((*it)[k].get<double>()))
      throw StateError(std::string("'") + key + "' holds a value that is not a finite number");
    v[static_cast<Eigen::Index>(k)] = (*it)[k].get<double>();
  }
  return v;
}

}  // namespace

CmaEs::CmaEs(const Eigen::VectorXd& mean, double sigma, const CmaEsOptions& options) {
  const Eigen::Index n = mean.size();
  if (n < 2) throw Error("cma-es: the search needs at least 2 dimensions, not " + std::to_string(n));
  if (!mean.allFinite()) throw Error("cma-es: the start holds a value that is not finite");
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw Error("cma-es: the step size must be a finite number above 0");
  if (options.population < 0 || options.population == 1 || options.population > 100000)
    throw Error("cma-es: a population of " + std::to_string(options.population) +
                " (0: the default, else 2 to 100000)");
  diagonal_ = n > options.full_covariance_limit;
  lambda_ = options.population > 0
                ? options.population
                : 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));
  mean_ = mean;
  sigma_ = sigma;
  p_sigma_ = Eigen::VectorXd::Zero(n);
  p_c_ = Eigen::VectorXd::Zero(n);
  if (diagonal_)
    c_diagonal_ = Eigen::VectorXd::Ones(n);
  else
    c_ = Eigen::MatrixXd::Identity(n, n);
  SetParameters();
  Decompose();
}

void CmaEs::SetParameters() {
  const double n = static_cast<double>(mean_.size());
  const double lambda = lambda_;
  mu_ = lambda_ / 2;
  chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  auto effective = [](const std::vector<double>& w, std::size_t from, std::size_t to) {
    double sum = 0, squares = 0;
    for (std::size_t i = from; i < to; ++i) {
      sum += w[i];
      squares += w[i] * w[i];
    }
    return squares > 0 ? sum * sum / squares : 0.0;
  };
  const std::size_t mu = static_cast<std::size_t>(mu_);
  if (diagonal_) {
    // sep-CMA-ES: mu positive weights, the rank-mu rate scaled by (n + 2) / 3
    std::vector<double> w(mu);
    for (std::size_t i = 0; i < mu; ++i)
      w[i] = std::log(mu_ + 1.0) - std::log(static_cast<double>(i + 1));
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    for (double& x : w) x /= total;
    mu_eff_ = effective(w, 0, mu);
    weights_ = w;
    c_1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff_);
    const double c_mu_full =
        2.0 / mu_eff_ / ((n + std::sqrt(2.0)) * (n + std::sqrt(2.0))) +
        (1.0 - 1.0 / mu_eff_) * std::min(1.0, (2.0 * mu_eff_ - 1.0) / ((n + 2) * (n + 2) + mu_eff_));
    c_mu_ = (n + 2.0) / 3.0 * c_mu_full;
    c_sigma_ = (mu_eff_ + 2.0) / (n + mu_eff_ + 3.0);
    c_c_ = 4.0 / (n + 4.0);
  } else {
    // the tutorial's defaults (eqs. 49-58): lambda weights, the last negative (active CMA)
    std::vector<double> w(static_cast<std::size_t>(lambda_));
    for (std::size_t i = 0; i < w.size(); ++i)
      w[i] = std::log((lambda + 1.0) / 2.0) - std::log(static_cast<double>(i + 1));
    mu_eff_ = effective(w, 0, mu);
    const double mu_eff_minus = effective(w, mu, w.size());
    c_1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff_);
    c_mu_ = std::min(1.0 - c_1_ - 1e-8,
                     2.0 * (mu_eff_ - 2.0 + 1.0 / mu_eff_) / ((n + 2) * (n + 2) + mu_eff_));
    const double alpha = std::min({1.0 + c_1_ / c_mu_, 1.0 + 2.0 * mu_eff_minus / (mu_eff_ + 2.0),
                                   (1.0 - c_1_ - c_mu_) / (n * c_mu_)});
    double positive = 0, negative = 0;
    for (double x : w) (x > 0 ? positive : negative) += std::abs(x);
    weights_.resize(w.size());
    for (std::size_t i = 0; i < w.size(); ++i)
      weights_[i] = w[i] >= 0 ? w[i] / positive : alpha * w[i] / negative;
    c_sigma_ = (mu_eff_ + 2.0) / (n + mu_eff_ + 5.0);
    c_c_ = (4.0 + mu_eff_ / n) / (n + 4.0 + 2.0 * mu_eff_ / n);
  }
  d_sigma_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff_ - 1.0) / (n + 1.0)) - 1.0) + c_sigma_;
}

void CmaEs::Decompose() {
  if (diagonal_) {
    d_ = c_diagonal_.cwiseMax(1e-16).cwiseSqrt();
    return;
  }
  // exactly symmetric (evaluated apart: c_ and its transpose alias), so that a state holding
  // the upper triangle continues the search to the bit
  c_ = (0.5 * (c_ + c_.transpose())).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c_);
  b_ = solver.eigenvectors();
  d_ = solver.eigenvalues().cwiseMax(1e-16).cwiseSqrt();
}

Eigen::MatrixXd CmaEs::covariance() const {
  if (diagonal_) return c_diagonal_.asDiagonal();
  return c_;
}

std::vector<Eigen::VectorXd> CmaEs::Ask(Rng& rng) {
  std::vector<Eigen::VectorXd> candidates;
  candidates.reserve(static_cast<std::size_t>(lambda_));
  Eigen::VectorXd z(mean_.size());
  for (int k = 0; k < lambda_; ++k) {
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = rng.Normal();
    const Eigen::VectorXd y =
        diagonal_ ? Eigen::VectorXd(d_.cwiseProduct(z)) : Eigen::VectorXd(b_ * d_.cwiseProduct(z));
    candidates.push_back(mean_ + sigma_ * y);
  }
  return candidates;
}

void CmaEs::Tell(const std::vector<Eigen::VectorXd>& candidates, const std::vector<double>& costs) {
  if (candidates.size() != static_cast<std::size_t>(lambda_) || costs.size() != candidates.size())
    throw Error("cma-es: told " + std::to_string(candidates.size()) + " candidates and " +
                std::to_string(costs.size()) + " costs, expected " + std::to_string(lambda_));
  for (const Eigen::VectorXd& x : candidates)
    if (x.size() != mean_.size() || !x.allFinite())
      throw Error("cma-es: a candidate of another dimension or with a value that is not finite");
  ++generation_;
  // best first; NaN last; ties in the order told
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (std::isnan(costs[a])) return false;
    return std::isnan(costs[b]) || costs[a] < costs[b];
  });
  const Eigen::Index n = mean_.size();
  const std::size_t count = diagonal_ ? static_cast<std::size_t>(mu_) : order.size();
  std::vector<Eigen::VectorXd> y(count);
  for (std::size_t i = 0; i < count; ++i) y[i] = (candidates[order[i]] - mean_) / sigma_;
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
  for (std::size_t i = 0; i < static_cast<std::size_t>(mu_); ++i) y_w += weights_[i] * y[i];
  mean_ += sigma_ * y_w;

  // step size: the path of C^(-1/2) y_w
  const Eigen::VectorXd whitened =
      diagonal_ ? Eigen::VectorXd(y_w.cwiseQuotient(d_))
                : Eigen::VectorXd(b_ * (b_.transpose() * y_w).cwiseQuotient(d_));
  p_sigma_ = (1.0 - c_sigma_) * p_sigma_ +
             std::sqrt(c_sigma_ * (2.0 - c_sigma_) * mu_eff_) * whitened;
  const double norm = p_sigma_.norm();
  sigma_ = std::min(kSigmaMax, sigma_ * std::exp(c_sigma_ / d_sigma_ * (norm / chi_n_ - 1.0)));

  // covariance: rank one (the evolution path, stalled while p_sigma is long) and rank mu
  const double stall =
      norm / std::sqrt(1.0 - std::pow(1.0 - c_sigma_, 2.0 * static_cast<double>(generation_)));
  const double h_sigma =
      stall < (1.4 + 2.0 / (static_cast<double>(n) + 1.0)) * chi_n_ ? 1.0 : 0.0;
  p_c_ = (1.0 - c_c_) * p_c_ + h_sigma * std::sqrt(c_c_ * (2.0 - c_c_) * mu_eff_) * y_w;
  const double delta = (1.0 - h_sigma) * c_c_ * (2.0 - c_c_);
  const double weight_sum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  const double keep = 1.0 + c_1_ * delta - c_1_ - c_mu_ * weight_sum;
  if (diagonal_) {
    Eigen::VectorXd rank_mu = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < count; ++i) rank_mu += weights_[i] * y[i].cwiseAbs2();
    c_diagonal_ = keep * c_diagonal_ + c_1_ * p_c_.cwiseAbs2() + c_mu_ * rank_mu;
  } else {
    Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t i = 0; i < count; ++i) {
      double w = weights_[i];
      // a negative weight is scaled so that the step it takes back is of length sqrt(n)
      if (w < 0) {
        const double length = (b_ * (b_.transpose() * y[i]).cwiseQuotient(d_)).squaredNorm();
        w *= static_cast<double>(n) / (length + 1e-8);
      }
      rank_mu += w * y[i] * y[i].transpose();
    }
    c_ = keep * c_ + c_1_ * p_c_ * p_c_.transpose() + c_mu_ * rank_mu;
  }
  Decompose();
}

nlohmann::json CmaEs::State() const {
  nlohmann::json j = {{"format", "evorof-cma-es 1"},
                      {"population", lambda_},
                      {"diagonal", diagonal_},
                      {"generation", generation_},
                      {"sigma", sigma_},
                      {"mean", Values(mean_)},
                      {"p_sigma", Values(p_sigma_)},
                      {"p_c", Values(p_c_)}};
  if (diagonal_) {
    j["covariance"] = Values(c_diagonal_);
  } else {
    std::vector<double> upper;  // row by row, on and above the diagonal
    for (Eigen::Index r = 0; r < c_.rows(); ++r)
      for (Eigen::Index c = r; c < c_.cols(); ++c) upper.push_back(c_(r, c));
    j["covariance"] = upper;
  }
  return j;
}

CmaEs CmaEs::FromState(const nlohmann::json& state) {
  if (!state.is_object() || state.value("format", "") != "evorof-cma-es 1")
    throw StateError("not a state of format 'evorof-cma-es 1'");
  const auto mean = state.find("mean");
  if (mean == state.end() || !mean->is_array() || mean->size() < 2 || mean->size() > 100000)
    throw StateError("'mean' is not 2 to 100000 numbers");
  const std::size_t n = mean->size();
  CmaEs es;
  es.mean_ = Vector(state, "mean", n);
  es.p_sigma_ = Vector(state, "p_sigma", n);
  es.p_c_ = Vector(state, "p_c", n);
  const auto number = [&](const char* key) -> const nlohmann::json& {
    const auto it = state.find(key);
    if (it == state.end() || !it->is_number()) throw StateError(std::string("no number '") + key + "'");
    return *it;
  };
  if (!number("population").is_number_integer() || number("population").get<long long>() < 2 ||
      number("population").get<long long>() > 100000)
    throw StateError("'population' is not a whole number from 2 to 100000");
  es.lambda_ = number("population").get<int>();
  if (!number("generation").is_number_integer() || number("generation").get<long long>() < 0)
    throw StateError("'generation' is not a whole number of at least 0");
  es.generation_ = number("generation").get<std::int64_t>();
  es.sigma_ = number("sigma").get<double>();
  if (!(es.sigma_ > 0) || !std::isfinite(es.sigma_)) throw StateError("'sigma' is not above 0");
  const auto diagonal = state.find("diagonal");
  if (diagonal == state.end() || !diagonal->is_boolean()) throw StateError("no boolean 'diagonal'");
  es.diagonal_ = diagonal->get<bool>();
  if (es.diagonal_) {
    es.c_diagonal_ = Vector(state, "covariance", n);
    if ((es.c_diagonal_.array() <= 0).any()) throw StateError("'covariance' is not positive");
  } else {
    const Eigen::VectorXd upper = Vector(state, "covariance", n * (n + 1) / 2);
    es.c_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    Eigen::Index k = 0;
    for (Eigen::Index r = 0; r < es.c_.rows(); ++r)
      for (Eigen::Index c = r; c < es.c_.cols(); ++c) es.c_(r, c) = es.c_(c, r) = upper[k++];
  }
  es.SetParameters();
  es.Decompose();
  return es;
}

}  // namespace evorof::search
