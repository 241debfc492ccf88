// The Bayesian network of §4.1: its value lists, densities, the exact posterior of App. A.2,
// the log prior and the free-parameter count.
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Cholesky>

#include "synthesis/bn_internal.h"
#include "synthesis/synthesis_internal.h"

namespace viewaware {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using synthesis_internal::kNegInf;

namespace synthesis_internal {

double LogSumExp(const double* values, int count) {
  double top = kNegInf;
  for (int i = 0; i < count; ++i) top = std::max(top, values[i]);
  if (!std::isfinite(top)) return top;
  double sum = 0.0;
  for (int i = 0; i < count; ++i) sum += std::exp(values[i] - top);
  return top + std::log(sum);
}

namespace {

int IndexOf(const std::vector<int>& values, int value) {
  const auto it = std::lower_bound(values.begin(), values.end(), value);
  return it != values.end() && *it == value ? static_cast<int>(it - values.begin()) : -1;
}

// ln N(x | mean, covariance) with its factorisation computed once.
class GaussianDensity {
 public:
  GaussianDensity(const VectorXd& mean, const MatrixXd& covariance, CovarianceModel model)
      : mean_(mean), diagonal_(model == CovarianceModel::kDiagonal) {
    const int d = static_cast<int>(mean.size());
    double log_det = 0.0;
    if (diagonal_) {
      inverse_variance_ = covariance.diagonal().cwiseInverse();
      log_normaliser_.resize(d);
      for (int i = 0; i < d; ++i) log_normaliser_[i] = -0.5 * std::log(2.0 * M_PI * covariance(i, i));
    } else {
      llt_.emplace(covariance);
      for (int i = 0; i < d; ++i) log_det += 2.0 * std::log(llt_->matrixL()(i, i));
    }
    constant_ = -0.5 * (d * std::log(2.0 * M_PI) + log_det);
  }

  // Full covariance: x has no missing entries.
  double operator()(const VectorXd& x) const {
    return constant_ - 0.5 * llt_->matrixL().solve(x - mean_).squaredNorm();
  }

  // Diagonal: the `count` observed entries (index[i], value[i]); the missing ones are
  // marginalised out.
  double Observed(const int* index, const double* value, int count) const {
    double sum = 0.0;
    for (int i = 0; i < count; ++i) {
      const double delta = value[i] - mean_[index[i]];
      sum += log_normaliser_[index[i]] - 0.5 * delta * delta * inverse_variance_[index[i]];
    }
    return sum;
  }

  bool diagonal() const { return diagonal_; }

 private:
  VectorXd mean_;
  bool diagonal_;
  VectorXd inverse_variance_, log_normaliser_;
  // Only for the full covariance. Engaged only once computed: Eigen 3.4 leaves a default
  // LLT's m_info uninitialised and its move constructor reads it (UBSan: invalid enum load
  // when a vector of densities reallocates).
  std::optional<Eigen::LLT<MatrixXd>> llt_;
  double constant_ = 0.0;
};

}  // namespace

void SetValueLists(const TrainingSet& data, double variance_scale, BnModel* model) {
  const int types = static_cast<int>(data.types.size());
  model->types = data.types;
  model->viewpoints = data.viewpoints;
  model->type_models.assign(types, TypeModel());
  for (int l = 0; l < types; ++l) {
    TypeModel& tm = model->type_models[l];
    std::set<int> counts;
    std::vector<std::set<int>> adjacency(types);
    std::vector<const VectorXd*> geometry;
    for (const Observation& o : data.observations) {
      const TypeObservation& t = o.types[l];
      counts.insert(t.count);
      if (t.count == 0) continue;
      geometry.push_back(&t.geometry);
      for (int j = 0; j < types; ++j) adjacency[j].insert(t.adjacency[j]);
    }
    tm.count_values.assign(counts.begin(), counts.end());
    tm.adjacency_values.assign(types, {});
    for (int j = 0; j < types; ++j) tm.adjacency_values[j].assign(adjacency[j].begin(), adjacency[j].end());
    if (geometry.empty()) {
      tm.adjacency_values.assign(types, {0});
      tm.prior_mean.resize(0);
      tm.prior_variance.resize(0);
      continue;
    }
    // Empirical Bayes: the prior is centred on the training mean, its variance a fraction of
    // the training variance (floored so a constant dimension stays proper).
    // Per dimension, over the observations where it is not missing (NaN).
    const int d = static_cast<int>(geometry.front()->size());
    VectorXd mean = VectorXd::Zero(d), variance = VectorXd::Zero(d), n = VectorXd::Zero(d);
    for (const VectorXd* x : geometry) {
      for (int i = 0; i < d; ++i) {
        if (!std::isnan((*x)[i])) mean[i] += (*x)[i], n[i] += 1.0;
      }
    }
    mean = mean.cwiseQuotient(n.cwiseMax(1.0));
    for (const VectorXd* x : geometry) {
      for (int i = 0; i < d; ++i) {
        if (!std::isnan((*x)[i])) variance[i] += ((*x)[i] - mean[i]) * ((*x)[i] - mean[i]);
      }
    }
    variance = variance.cwiseQuotient(n.cwiseMax(1.0));
    const double floor = 1e-9 + 1e-6 * (d > 0 ? variance.maxCoeff() : 0.0);
    tm.prior_mean = mean;
    tm.prior_variance = variance_scale * variance.cwiseMax(floor);
  }
}

PreparedData Prepare(const BnModel& model, const TrainingSet& data) {
  PreparedData prepared;
  const int K = static_cast<int>(data.observations.size());
  const int types = static_cast<int>(data.types.size());
  prepared.observations = K;
  prepared.viewpoint.resize(K);
  for (int k = 0; k < K; ++k) prepared.viewpoint[k] = data.observations[k].viewpoint;
  prepared.types.resize(types);
  for (int l = 0; l < types; ++l) {
    const TypeModel& tm = model.type_models[l];
    PreparedType& pt = prepared.types[l];
    pt.dim = GeometryDim(tm);
    pt.has.assign(K, 0);
    pt.dim_matches.assign(K, 0);
    pt.count_index.assign(K, -1);
    pt.entries = types;
    pt.adjacency_index.assign(static_cast<size_t>(K) * types, -1);
    pt.observed_begin.assign(K + 1, 0);
    for (int k = 0; k < K; ++k) {
      const TypeObservation& t = data.observations[k].types[l];
      pt.count_index[k] = IndexOf(tm.count_values, t.count);
      pt.observed_begin[k + 1] = pt.observed_begin[k];
      if (t.count == 0) continue;
      pt.has[k] = 1;
      pt.dim_matches[k] = t.geometry.size() == pt.dim;
      for (int i = 0; i < t.geometry.size(); ++i) {
        if (std::isnan(t.geometry[i])) continue;
        pt.observed_index.push_back(i);
        pt.observed_value.push_back(t.geometry[i]);
        ++pt.observed_begin[k + 1];
      }
      pt.present.push_back(k);
      for (int j = 0; j < types; ++j) {
        pt.adjacency_index[static_cast<size_t>(k) * types + j] = IndexOf(tm.adjacency_values[j], t.adjacency[j]);
      }
    }
  }
  return prepared;
}

MatrixXd ComponentLogLikelihoods(const BnModel& model, const TrainingSet& data,
                                 const PreparedData& prepared, int type) {
  const TypeModel& tm = model.type_models[type];
  const PreparedType& pt = prepared.types[type];
  const int styles = model.structure.s[type];
  MatrixXd e = MatrixXd::Zero(prepared.observations, styles);
  std::vector<GaussianDensity> densities;
  for (int s = 0; s < styles; ++s) densities.emplace_back(tm.mean[s], tm.covariance[s], model.covariance);
  const int entries = static_cast<int>(tm.adjacency_values.size());
  std::vector<MatrixXd> log_adjacency(entries);
  for (int j = 0; j < entries; ++j) log_adjacency[j] = tm.p_adjacency[j].array().log();
  for (int k : pt.present) {
    const int begin = pt.observed_begin[k], observed = pt.observed_begin[k + 1] - begin;
    const int* adjacency = &pt.adjacency_index[static_cast<size_t>(k) * pt.entries];
    for (int s = 0; s < styles; ++s) {
      double value = kNegInf;
      if (pt.dim_matches[k]) {
        value = densities[s].diagonal()
                    ? densities[s].Observed(&pt.observed_index[begin], &pt.observed_value[begin], observed)
                    : densities[s](data.observations[k].types[type].geometry);
      }
      for (int j = 0; j < entries && std::isfinite(value); ++j) {
        const int index = adjacency[j];
        value = index < 0 ? kNegInf : value + log_adjacency[j](s, index);
      }
      e(k, s) = value;
    }
  }
  return e;
}

}  // namespace synthesis_internal

namespace bn_internal {

using synthesis_internal::ComponentLogLikelihoods;
using synthesis_internal::LogSumExp;
using synthesis_internal::PreparedData;
using synthesis_internal::PreparedType;

double EStep(const BnModel& model, const TrainingSet& data, const PreparedData& prepared,
             Stats* stats, BnPosterior* posterior) {
  const int K = prepared.observations;
  const int R = model.structure.r;
  const int types = static_cast<int>(model.type_models.size());
  if (stats) *stats = EmptyStats(model, K);
  if (posterior) {
    posterior->r = MatrixXd::Zero(K, R);
    posterior->s.assign(types, MatrixXd());
    for (int l = 0; l < types; ++l) posterior->s[l] = MatrixXd::Zero(K, model.structure.s[l] + 1);
    posterior->log_evidence = VectorXd::Zero(K);
  }
  // Logs of the CPTs, once.
  const VectorXd log_r = model.p_r.array().log();
  const VectorXd log_v = model.p_v.array().log();
  std::vector<MatrixXd> log_count(types);
  std::vector<std::vector<MatrixXd>> log_style(types);
  std::vector<MatrixXd> e(types);
  for (int l = 0; l < types; ++l) {
    const TypeModel& tm = model.type_models[l];
    log_count[l] = tm.p_count.array().log();
    for (const MatrixXd& p : tm.p_style) log_style[l].push_back(p.array().log());
    e[l] = ComponentLogLikelihoods(model, data, prepared, l);
  }
  // q(S_l = s | R = r, O_k) at offset[l] + s of row r (the styles of every type side by side).
  std::vector<int> offset(types + 1, 0);
  for (int l = 0; l < types; ++l) offset[l + 1] = offset[l] + model.structure.s[l];
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> style_given_r(R, offset[types]);
  double total = 0.0;
  std::vector<double> logits(R);
  for (int k = 0; k < K; ++k) {
    const int v = prepared.viewpoint[k];
    for (int r = 0; r < R; ++r) {
      double value = log_r[r] + log_v[v];
      for (int l = 0; l < types && std::isfinite(value); ++l) {
        const int ci = prepared.types[l].count_index[k];
        if (ci < 0) {
          value = kNegInf;
          break;
        }
        value += log_count[l](r, ci);
        if (!prepared.types[l].has[k]) continue;
        // sum over S_l of P(S_l | R, V) p(C_l | S_l) P(D_l | S_l): the S_l factorise given R, V.
        const int styles = model.structure.s[l];
        double* terms = &style_given_r(r, offset[l]);
        for (int s = 0; s < styles; ++s) terms[s] = log_style[l][v](r, s) + e[l](k, s);
        const double norm = styles > 0 ? LogSumExp(terms, styles) : kNegInf;
        for (int s = 0; s < styles; ++s) terms[s] = std::isfinite(norm) ? std::exp(terms[s] - norm) : 0.0;
        value += norm;
      }
      logits[r] = value;
    }
    const double evidence = LogSumExp(logits.data(), R);
    total += evidence;
    if (posterior) posterior->log_evidence[k] = evidence;
    if (!std::isfinite(evidence)) continue;
    for (int r = 0; r < R; ++r) {
      const double q_r = std::exp(logits[r] - evidence);
      if (posterior) posterior->r(k, r) = q_r;
      if (stats) {
        stats->r[r] += q_r;
        for (int l = 0; l < types; ++l) stats->count[l](r, prepared.types[l].count_index[k]) += q_r;
      }
      if (q_r == 0.0) continue;
      for (int l = 0; l < types; ++l) {
        if (!prepared.types[l].has[k]) {
          if (posterior) posterior->s[l](k, 0) += q_r;
          continue;
        }
        const int styles = model.structure.s[l];
        for (int s = 0; s < styles; ++s) {
          const double q = q_r * style_given_r(r, offset[l] + s);
          if (posterior) posterior->s[l](k, s + 1) += q;
          if (stats) {
            stats->style[l][v](r, s) += q;
            stats->weight[l](k, s) += q;
          }
        }
      }
    }
    if (stats) stats->v[v] += 1.0;
  }
  if (stats) AccumulateAdjacency(model, prepared, stats);
  return total;
}

Stats EmptyStats(const BnModel& model, int observations) {
  const int R = model.structure.r;
  const int types = static_cast<int>(model.type_models.size());
  Stats stats;
  stats.r = VectorXd::Zero(R);
  stats.v = VectorXd::Zero(model.viewpoints);
  stats.count.resize(types);
  stats.style.resize(types);
  stats.weight.resize(types);
  stats.adjacency.resize(types);
  for (int l = 0; l < types; ++l) {
    const TypeModel& tm = model.type_models[l];
    const int styles = model.structure.s[l];
    stats.count[l] = MatrixXd::Zero(R, static_cast<int>(tm.count_values.size()));
    stats.style[l].assign(model.viewpoints, MatrixXd::Zero(R, styles));
    stats.weight[l] = MatrixXd::Zero(observations, styles);
    for (const std::vector<int>& values : tm.adjacency_values) {
      stats.adjacency[l].push_back(MatrixXd::Zero(styles, static_cast<int>(values.size())));
    }
  }
  return stats;
}

void AccumulateAdjacency(const BnModel& model, const PreparedData& prepared, Stats* stats) {
  for (size_t l = 0; l < model.type_models.size(); ++l) {
    const int styles = model.structure.s[l];
    const synthesis_internal::PreparedType& pt = prepared.types[l];
    for (int k : pt.present) {
      const int* index = &pt.adjacency_index[static_cast<size_t>(k) * pt.entries];
      for (int j = 0; j < pt.entries; ++j) {
        for (int s = 0; s < styles; ++s) stats->adjacency[l][j](s, index[j]) += stats->weight[l](k, s);
      }
    }
  }
}

namespace {

// ln Gamma(x) without std::lgamma's write to the global signgam (candidates are fitted on
// several threads).
double LogGamma(double x) {
  int sign = 0;
  return lgamma_r(x, &sign);
}

double CptAlpha(double ess, int configurations, int states) {
  return 1.0 + ess / (static_cast<double>(configurations) * states);
}

// psi(x) and psi'(x) for x >= 1 (the pooling's arguments are 1 + beta p in [1, 1 + beta]):
// the recurrences up to x >= 10, then the asymptotic series (error < 1e-12 there: the first
// term dropped is 1 / (132 x^10)).
double Digamma(double x) {
  double value = 0.0;
  for (; x < 10.0; x += 1.0) value -= 1.0 / x;
  const double f = 1.0 / (x * x);
  return value + std::log(x) - 0.5 / x - f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f / 240)));
}

double Trigamma(double x) {
  double value = 0.0;
  for (; x < 10.0; x += 1.0) value += 1.0 / (x * x);
  const double f = 1.0 / (x * x);
  return value + 1.0 / x + 0.5 * f + f / x * (1.0 / 6 - f * (1.0 / 30 - f * (1.0 / 42 - f / 30)));
}

// The root of a decreasing function on [lo, hi] (f(lo) >= 0 >= f(hi)): Newton steps, kept
// inside the bracket, bisecting where a step would leave it; done when a Newton step moves x
// by less than 1e-14 of itself (Newton converges from one side, so the bracket need not
// shrink), the bracket is that narrow or |f| <= f_tolerance.
template <typename Function>
double DecreasingRoot(const Function& f_and_slope, double lo, double hi, double x, double f_tolerance = 0.0) {
  for (int i = 0; i < 100; ++i) {
    const auto [f, slope] = f_and_slope(x);
    if (f > 0.0) lo = x; else hi = x;
    const double tolerance = 1e-14 * std::abs(x);
    if (std::abs(f) <= f_tolerance || hi - lo <= tolerance) break;
    const double newton = x - f / slope;
    if (newton > lo && newton < hi) {
      const bool done = std::abs(newton - x) <= tolerance;
      x = newton;
      if (done) break;
    } else {
      x = 0.5 * (lo + hi);
    }
  }
  return x;
}

VectorXd PooledStyleRow(const std::vector<MatrixXd>& p_style, int r, double beta, double alpha,
                        const VectorXd* guess) {
  const int S = static_cast<int>(p_style[0].cols()), V = static_cast<int>(p_style.size());
  if (S == 1) return VectorXd::Ones(1);
  // G(x) = sum_s [c_s x_s - V ln Gamma(1 + beta x_s) + (alpha - 1) ln x_s] over the simplex
  // is concave; its maximum has g_s(x_s) = lambda for all s, g_s = dG/dx_s decreasing in x_s
  // from +inf to -inf, and sum_s x_s(lambda) decreasing in lambda.
  VectorXd c = VectorXd::Zero(S);
  for (const MatrixXd& p : p_style) c += beta * p.row(r).transpose().array().log().matrix();
  const double a1 = alpha - 1.0;
  auto g = [&](int s, double x) { return c[s] - V * beta * Digamma(1.0 + beta * x) + a1 / x; };
  auto slope = [&](double x) { return -V * beta * beta * Trigamma(1.0 + beta * x) - a1 / (x * x); };
  VectorXd x = guess && guess->size() == S ? *guess : VectorXd::Constant(S, 1.0 / S);
  // x_s(lambda) <= 1 for lambda >= g_s(1); and g_s(x) >= lambda below the x_min below.
  auto solve = [&](double lambda) {
    for (int s = 0; s < S; ++s) {
      const double room = lambda - c[s] + V * beta * Digamma(1.0 + beta);
      const double lo = room > a1 ? a1 / room : 1e-300;
      x[s] = DecreasingRoot([&](double t) { return std::pair{g(s, t) - lambda, slope(t)}; }, lo, 1.0,
                            std::min(1.0, std::max(lo, x[s])));
    }
  };
  double lambda_lo = kNegInf, lambda_hi = kNegInf;
  for (int s = 0; s < S; ++s) {
    lambda_lo = std::max(lambda_lo, g(s, 1.0));
    lambda_hi = std::max(lambda_hi, g(s, 1.0 / S));
  }
  // From the guess (the previous iteration's row): lambda where its largest entry sits.
  Eigen::Index top = 0;
  x.maxCoeff(&top);
  const double from_guess = g(static_cast<int>(top), x[top]);
  DecreasingRoot(
      [&](double lambda) {
        solve(lambda);
        double derivative = 0.0;
        for (int s = 0; s < S; ++s) derivative += 1.0 / slope(x[s]);
        return std::pair{x.sum() - 1.0, derivative};
      },
      lambda_lo, lambda_hi,
      guess && from_guess > lambda_lo && from_guess < lambda_hi ? from_guess : 0.5 * (lambda_lo + lambda_hi),
      1e-15);
  return x / x.sum();
}

// The mode of Dirichlet(alpha) posterior given expected counts: (n_i + alpha - 1) / (...).
VectorXd DirichletMap(const VectorXd& counts, double alpha) {
  const int n = static_cast<int>(counts.size());
  VectorXd p = (counts.array() + (alpha - 1.0)).matrix();
  const double total = p.sum();
  if (!(total > 0.0)) return VectorXd::Constant(n, 1.0 / n);
  return p / total;
}

MatrixXd RowsDirichletMap(const MatrixXd& counts, double alpha) {
  MatrixXd p(counts.rows(), counts.cols());
  for (int r = 0; r < counts.rows(); ++r) p.row(r) = DirichletMap(counts.row(r).transpose(), alpha).transpose();
  return p;
}

double DirichletLogDensity(const VectorXd& p, double alpha) {
  const int n = static_cast<int>(p.size());
  if (n <= 1) return 0.0;
  double value = LogGamma(n * alpha) - n * LogGamma(alpha);
  if (alpha != 1.0) value += (alpha - 1.0) * p.array().log().sum();
  return value;
}

double RowsDirichletLogDensity(const MatrixXd& p, double alpha) {
  double value = 0.0;
  for (int r = 0; r < p.rows(); ++r) value += DirichletLogDensity(p.row(r).transpose(), alpha);
  return value;
}

double LogMultivariateGamma(double x, int d) {
  double value = 0.25 * d * (d - 1) * std::log(M_PI);
  for (int j = 1; j <= d; ++j) value += LogGamma(x + 0.5 * (1 - j));
  return value;
}

// The C_l prior of one style: Normal-inverse-gamma per dimension (diagonal) or
// Normal-inverse-Wishart (full), both with nu pseudo-observations of variance tau^2.
double GeometryLogPrior(const BnModel& model, const TypeModel& tm, const VectorXd& mean,
                        const MatrixXd& covariance) {
  const int d = static_cast<int>(mean.size());
  const double kappa = model.mean_prior_weight, nu = model.covariance_prior_weight;
  const VectorXd delta = mean - tm.prior_mean;
  if (model.covariance == CovarianceModel::kDiagonal) {
    const double a0 = 0.5 * nu;
    double value = 0.0;
    for (int i = 0; i < d; ++i) {
      const double var = covariance(i, i), b0 = 0.5 * nu * tm.prior_variance[i];
      value += -0.5 * std::log(2.0 * M_PI * var / kappa) - 0.5 * kappa * delta[i] * delta[i] / var;
      value += a0 * std::log(b0) - LogGamma(a0) - (a0 + 1.0) * std::log(var) - b0 / var;
    }
    return value;
  }
  const double nu0 = nu + d - 1.0;
  const Eigen::LLT<MatrixXd> llt(covariance);
  double log_det = 0.0;
  for (int i = 0; i < d; ++i) log_det += 2.0 * std::log(llt.matrixL()(i, i));
  const VectorXd psi = nu * tm.prior_variance;
  const MatrixXd inverse = llt.solve(MatrixXd::Identity(d, d));
  double value = -0.5 * (d * std::log(2.0 * M_PI / kappa) + log_det) -
                 0.5 * kappa * delta.dot(inverse * delta);
  value += 0.5 * nu0 * psi.array().log().sum() - 0.5 * nu0 * d * std::log(2.0) -
           LogMultivariateGamma(0.5 * nu0, d) - 0.5 * (nu0 + d + 1.0) * log_det -
           0.5 * (inverse.diagonal().array() * psi.array()).sum();
  return value;
}

// The MAP mean and covariance of one style from weighted observations (two passes).
void GeometryMap(const BnModel& model, const TypeModel& tm, const TrainingSet& data, int type,
                 const PreparedType& pt, const Eigen::VectorXd& weight, VectorXd* mean,
                 MatrixXd* covariance) {
  const std::vector<int>& present = pt.present;
  const int d = static_cast<int>(tm.prior_mean.size());
  const double kappa = model.mean_prior_weight, nu = model.covariance_prior_weight;
  if (model.covariance == CovarianceModel::kDiagonal) {
    // Each dimension on its own, over the observations where it is not missing (NaN):
    // mu = (sum w x + kappa mu0) / (n + kappa),
    // sigma^2 = (b0 + ½ sum w (x - mu)^2 + ½ kappa (mu - mu0)^2) / (a0 + n/2 + 3/2),
    // a0 = nu/2, b0 = nu tau^2/2.
    VectorXd n = VectorXd::Zero(d), sum = VectorXd::Zero(d), scatter = VectorXd::Zero(d);
    for (int k : present) {
      for (int e = pt.observed_begin[k]; e < pt.observed_begin[k + 1]; ++e) {
        n[pt.observed_index[e]] += weight[k], sum[pt.observed_index[e]] += weight[k] * pt.observed_value[e];
      }
    }
    *mean = (sum + kappa * tm.prior_mean).cwiseQuotient((n.array() + kappa).matrix());
    for (int k : present) {
      for (int e = pt.observed_begin[k]; e < pt.observed_begin[k + 1]; ++e) {
        const int i = pt.observed_index[e];
        scatter[i] += weight[k] * (pt.observed_value[e] - (*mean)[i]) * (pt.observed_value[e] - (*mean)[i]);
      }
    }
    const VectorXd q = 0.5 * nu * tm.prior_variance + 0.5 * scatter +
                       0.5 * kappa * (*mean - tm.prior_mean).cwiseAbs2();
    *covariance = q.cwiseQuotient((0.5 * nu + 0.5 * n.array() + 1.5).matrix()).asDiagonal();
    return;
  }
  double n = 0.0;
  VectorXd sum = VectorXd::Zero(d);
  for (int k : present) {
    n += weight[k];
    sum += weight[k] * data.observations[k].types[type].geometry;
  }
  *mean = (sum + kappa * tm.prior_mean) / (n + kappa);
  MatrixXd scatter = MatrixXd::Zero(d, d);
  for (int k : present) {
    const VectorXd delta = data.observations[k].types[type].geometry - *mean;
    scatter.noalias() += weight[k] * delta * delta.transpose();
  }
  // Sigma = (Psi + scatter + kappa delta delta^T) / (n + nu0 + d + 2), nu0 = nu + d - 1
  const VectorXd to_prior = *mean - tm.prior_mean;
  MatrixXd b = scatter + kappa * to_prior * to_prior.transpose();
  b.diagonal() += nu * tm.prior_variance;
  *covariance = b / (n + nu + 2.0 * d + 1.0);
}

}  // namespace

bool PoolsStyles(const BnModel& model) { return model.style_pooling > 0.0 && model.viewpoints > 1; }

MatrixXd PooledStyleRows(const BnModel& model, const TypeModel& tm) {
  const int R = model.structure.r, V = model.viewpoints;
  if (static_cast<int>(tm.p_style.size()) != V || tm.p_style[0].rows() != R || tm.p_style[0].cols() == 0) return {};
  const int styles = static_cast<int>(tm.p_style[0].cols());
  if (tm.p_style_pooled.rows() == R && tm.p_style_pooled.cols() == styles) return tm.p_style_pooled;
  MatrixXd pooled(R, styles);
  const double alpha = CptAlpha(model.dirichlet_ess, R, styles);
  for (int r = 0; r < R; ++r) {
    pooled.row(r) = PooledStyleRow(tm.p_style, r, model.style_pooling, alpha, nullptr).transpose();
  }
  return pooled;
}

void MStep(const TrainingSet& data, const PreparedData& prepared, const Stats& stats,
           BnModel* model) {
  const double ess = model->dirichlet_ess;
  const int R = model->structure.r, V = model->viewpoints;
  model->p_r = DirichletMap(stats.r, CptAlpha(ess, 1, R));
  model->p_v = DirichletMap(stats.v, CptAlpha(ess, 1, V));
  for (size_t l = 0; l < model->type_models.size(); ++l) {
    TypeModel& tm = model->type_models[l];
    tm.p_count = RowsDirichletMap(stats.count[l], CptAlpha(ess, R, static_cast<int>(stats.count[l].cols())));
    const int styles = model->structure.s[l];
    tm.p_style.resize(V);
    if (PoolsStyles(*model) && styles > 0) {
      // Towards the pooled rows of the current parameters (the generalised EM of
      // BnModel::style_pooling): P(S_l = s | r, v) = (n_rvs + beta pbar_rs) / (n_rv + beta).
      const double beta = model->style_pooling, alpha = CptAlpha(ess, R, styles);
      MatrixXd pooled = PooledStyleRows(*model, tm);
      if (pooled.size() == 0) pooled = MatrixXd::Constant(R, styles, 1.0 / styles);  // the first M-step
      for (int v = 0; v < V; ++v) {
        MatrixXd p = stats.style[l][v] + beta * pooled;
        for (int r = 0; r < R; ++r) p.row(r) /= p.row(r).sum();
        tm.p_style[v] = p;
      }
      // The rows that maximise the prior of the new P(S_l | R, V), for LogPrior and the next
      // M-step, from the old ones.
      for (int r = 0; r < R; ++r) {
        const VectorXd old = pooled.row(r).transpose();
        pooled.row(r) = PooledStyleRow(tm.p_style, r, beta, alpha, &old).transpose();
      }
      tm.p_style_pooled = pooled;
    } else {
      for (int v = 0; v < V; ++v) tm.p_style[v] = RowsDirichletMap(stats.style[l][v], CptAlpha(ess, R * V, styles));
      tm.p_style_pooled.resize(0, 0);
    }
    tm.mean.resize(styles);
    tm.covariance.resize(styles);
    for (int s = 0; s < styles; ++s) {
      GeometryMap(*model, tm, data, static_cast<int>(l), prepared.types[l],
                  stats.weight[l].col(s), &tm.mean[s], &tm.covariance[s]);
    }
    tm.p_adjacency.resize(stats.adjacency[l].size());
    for (size_t j = 0; j < stats.adjacency[l].size(); ++j) {
      const MatrixXd& counts = stats.adjacency[l][j];
      tm.p_adjacency[j] = RowsDirichletMap(counts, CptAlpha(ess, static_cast<int>(counts.rows()), static_cast<int>(counts.cols())));
    }
  }
}

}  // namespace bn_internal

double LogPrior(const BnModel& model) {
  using bn_internal::CptAlpha;
  using bn_internal::DirichletLogDensity;
  using bn_internal::LogGamma;
  using bn_internal::RowsDirichletLogDensity;
  const double ess = model.dirichlet_ess;
  const int R = model.structure.r, V = model.viewpoints;
  auto rows_density = [&](const MatrixXd& p, int configurations) {
    return RowsDirichletLogDensity(p, CptAlpha(ess, configurations, static_cast<int>(p.cols())));
  };
  double value = DirichletLogDensity(model.p_r, CptAlpha(ess, 1, R)) +
                 DirichletLogDensity(model.p_v, CptAlpha(ess, 1, V));
  for (size_t l = 0; l < model.type_models.size(); ++l) {
    const TypeModel& tm = model.type_models[l];
    value += rows_density(tm.p_count, R);
    const int styles = model.structure.s[l];
    if (styles == 0) continue;
    if (bn_internal::PoolsStyles(model)) {
      // ln Dir(pbar_r; BDeu) + sum_v ln Dir(P(S_l | r, v); 1 + beta pbar_r), pbar_r the
      // pooled row that maximises it (BnModel::style_pooling).
      const double beta = model.style_pooling, alpha = CptAlpha(ess, R, styles);
      const MatrixXd pooled_rows = bn_internal::PooledStyleRows(model, tm);
      for (int r = 0; r < R; ++r) {
        const VectorXd pooled = pooled_rows.row(r).transpose();
        value += DirichletLogDensity(pooled, alpha);
        for (int v = 0; v < V; ++v) {
          value += LogGamma(styles + beta);
          for (int s = 0; s < styles; ++s) {
            value += beta * pooled[s] * std::log(tm.p_style[v](r, s)) - LogGamma(1.0 + beta * pooled[s]);
          }
        }
      }
    } else {
      for (const MatrixXd& p : tm.p_style) value += rows_density(p, R * V);
    }
    for (int s = 0; s < styles; ++s) {
      value += bn_internal::GeometryLogPrior(model, tm, tm.mean[s], tm.covariance[s]);
    }
    for (const MatrixXd& p : tm.p_adjacency) value += rows_density(p, static_cast<int>(p.rows()));
  }
  return value;
}

BnPosterior ComputePosterior(const BnModel& model, const TrainingSet& data) {
  BnPosterior posterior;
  bn_internal::EStep(model, data, synthesis_internal::Prepare(model, data), nullptr, &posterior);
  return posterior;
}

double LogLikelihood(const BnModel& model, const TrainingSet& data) {
  return bn_internal::EStep(model, data, synthesis_internal::Prepare(model, data), nullptr, nullptr);
}

int FreeParameterCount(const BnModel& model) {
  const int R = model.structure.r, V = model.viewpoints;
  int m = (R - 1) + (V - 1);
  for (size_t l = 0; l < model.type_models.size(); ++l) {
    const TypeModel& tm = model.type_models[l];
    const int styles = model.structure.s[l];
    m += R * (static_cast<int>(tm.count_values.size()) - 1);
    if (styles == 0) continue;
    const int d = synthesis_internal::GeometryDim(tm);
    const int cov = model.covariance == CovarianceModel::kDiagonal ? d : d * (d + 1) / 2;
    m += R * V * (styles - 1) + styles * (d + cov);
    for (const std::vector<int>& values : tm.adjacency_values) {
      m += styles * (static_cast<int>(values.size()) - 1);
    }
  }
  return m;
}

std::string BnStructure::ToString(const std::vector<std::string>& types) const {
  std::ostringstream out;
  out << "R=" << r;
  for (size_t l = 0; l < s.size(); ++l) {
    out << ' ' << (l < types.size() ? types[l] : "S" + std::to_string(l)) << '=' << s[l];
  }
  return out.str();
}

bool TrainingSet::IsValid(std::string* why) const {
  auto fail = [&](const std::string& source, const std::string& field, const std::string& reason) {
    if (why) *why = (source.empty() ? std::string("training set") : source) + ": " + field + ": " + reason;
    return false;
  };
  const int L = static_cast<int>(types.size());
  if (L == 0) return fail("", "types", "no component types");
  if (viewpoints < 1) return fail("", "viewpoints", "must be at least 1");
  if (observations.empty()) return fail("", "observations", "no observations");
  std::vector<int> dims(L, -1);
  for (const Observation& o : observations) {
    if (static_cast<int>(o.types.size()) != L) {
      return fail(o.source, "types", "expected " + std::to_string(L) + " entries, got " + std::to_string(o.types.size()));
    }
    if (o.viewpoint < 0 || o.viewpoint >= viewpoints) {
      return fail(o.source, "viewpoint", std::to_string(o.viewpoint) + " is outside 0.." + std::to_string(viewpoints - 1));
    }
    for (int l = 0; l < L; ++l) {
      const TypeObservation& t = o.types[l];
      const std::string field = types[l];
      if (t.count < 0) return fail(o.source, field + ".count", "negative");
      if (static_cast<int>(t.adjacency.size()) != L) {
        return fail(o.source, field + ".adjacency", "expected " + std::to_string(L) + " entries, got " + std::to_string(t.adjacency.size()));
      }
      for (int a : t.adjacency) {
        if (a < 0) return fail(o.source, field + ".adjacency", "negative");
        if (t.count == 0 && a != 0) return fail(o.source, field + ".adjacency", "non-zero for an absent type");
      }
      if (t.count == 0) {
        if (t.geometry.size() != 0) return fail(o.source, field + ".geometry", "given for an absent type");
        continue;
      }
      if (t.geometry.size() == 0) return fail(o.source, field + ".geometry", "missing for a present type");
      if (t.geometry.array().isInf().any()) return fail(o.source, field + ".geometry", "infinite");
      if (dims[l] < 0) dims[l] = static_cast<int>(t.geometry.size());
      if (t.geometry.size() != dims[l]) {
        return fail(o.source, field + ".geometry", "dimension " + std::to_string(t.geometry.size()) + ", others have " + std::to_string(dims[l]));
      }
    }
  }
  return true;
}

}  // namespace viewaware
