#include "contactid/stream/stream_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "contactid/errors.hpp"
#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/estimate/task_options.hpp"

namespace contactid::stream {
namespace {

// As the offline segmentation: exact data have no noise to measure, and
// whitening by zero would divide by zero.
constexpr double kNoiseFloor = 1e-9;
// A warm-up that cannot estimate the noise stops after this many times its
// length, so that memory stays bounded.
constexpr std::size_t kWarmUpLimit = 10;

// Whether two bound contacts give the same rows at every pose: the same
// plugins (one instance, or instances of one plugin class: plugins are
// default-constructed and describe() is const) and the same split of the
// coordinates. Names and parameter names only decide columns, not values.
bool same_rows(const BoundContact& a, const BoundContact& b) {
  auto same_plugin = [](const auto& p, const auto& q) {
    return p == q || (&p->descriptor() == &q->descriptor() && typeid(*p) == typeid(*q));
  };
  return same_plugin(a.model, b.model) && same_plugin(a.motion, b.motion) &&
         a.constant_coordinates == b.constant_coordinates &&
         a.free_coordinates == b.free_coordinates;
}

}  // namespace

StreamSetup stream_setup(const TaskConfig& task, std::vector<StateModel> states) {
  const EstimationOptions estimation = estimation_options(task);
  SegmentationSetup offline = segmentation_setup(task, std::move(states), estimation);
  StreamSetup setup;
  setup.states = std::move(offline.states);
  setup.network = std::move(offline.network);
  setup.scores = offline.scores;
  setup.scores.alignment = WindowAlignment::trailing;
  setup.noise = offline.noise;
  setup.fixed.assign(setup.states.size(), FixedValues{});
  setup.max_std = task.estimation.max_std;
  setup.estimation = estimation;
  return setup;
}

StreamEngine::StreamEngine(StreamSetup setup) : setup_(std::move(setup)), filter_(setup_.network) {
  const std::size_t S = setup_.states.size();
  if (S != setup_.network.states.size())
    throw std::invalid_argument("StreamEngine: the states and the network differ");
  setup_.fixed.resize(S);
  scorers_.resize(S);
  information_.resize(S);
  globals_.resize(S);
  estimate_cache_.resize(S);
  scores_.assign(S, 0.0);
  within_cap_.assign(S, 0);
  for (std::size_t s = 0; s < S; ++s) {
    globals_[s] = setup_.states[s].global_parameters();
    std::map<std::size_t, std::pair<double, double>> prior;
    const FixedValues& f = setup_.fixed[s];
    for (std::size_t j = 0; j < globals_[s].size(); ++j) {
      const std::string& name = globals_[s][j];
      const auto v = f.values.find(name);
      const auto row = f.covariance.find(name);
      if (v == f.values.end() || row == f.covariance.end()) continue;
      const auto c = row->second.find(name);
      if (c != row->second.end() && c->second > 0.0) prior[j] = {v->second, std::sqrt(c->second)};
    }
    information_[s] =
        StateInformation(globals_[s].size(), setup_.states[s].local_unknowns().size(), prior);
  }
  step_.state = setup_.network.initial;
  step_.posterior = filter_.posterior();
  if (setup_.noise) start(*setup_.noise);
}

void StreamEngine::start(const PoseNoise& noise) {
  noise_ = noise;
  const std::size_t S = setup_.states.size();
  state_contacts_.assign(S, {});
  exact_scorers_.assign(S, std::nullopt);
  for (std::size_t s = 0; s < S; ++s) {
    const auto& contacts = setup_.states[s].contacts;
    if (contacts.empty()) continue;
    if (setup_.states[s].only_exact_conditions()) {
      exact_scorers_[s].emplace(setup_.states[s], setup_.fixed[s], noise, setup_.scores);
      continue;
    }
    scorers_[s].emplace(setup_.states[s], setup_.fixed[s], noise, setup_.scores);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      std::size_t u = 0;
      while (
          u < contacts_.size() &&
          !same_rows(setup_.states[contacts_[u].first].contacts[contacts_[u].second], contacts[c]))
        ++u;
      if (u == contacts_.size()) contacts_.emplace_back(s, c);
      state_contacts_[s].push_back(u);
    }
    pointers_.resize(std::max(pointers_.size(), contacts.size()));
  }
  sensitivities_.resize(contacts_.size());
}

void StreamEngine::score(const PoseMatrix& pose) {
  for (std::size_t u = 0; u < contacts_.size(); ++u)
    contact_sensitivity(setup_.states[contacts_[u].first].contacts[contacts_[u].second], pose,
                        sensitivities_[u]);
  for (std::size_t s = 0; s < scorers_.size(); ++s) {
    if (exact_scorers_[s]) {
      scores_[s] = exact_scorers_[s]->score(pose);
      within_cap_[s] = 0;  // no rows to estimate from
      continue;
    }
    if (!scorers_[s]) continue;  // free: the reference, score 0
    const std::vector<std::size_t>& own = state_contacts_[s];
    for (std::size_t c = 0; c < own.size(); ++c) pointers_[c] = &sensitivities_[own[c]];
    const CausalScore c =
        scorers_[s]->push(std::span<const ContactSensitivity* const>(pointers_.data(), own.size()));
    scores_[s] = c.score;
    within_cap_[s] = c.within_cap;
  }
  filter_.push(scores_);
  const std::size_t state = filter_.most_likely();
  if (decided_ && *decided_ != state) {
    information_[*decided_].close_segment();
    changed(*decided_);
  }
  decided_ = state;
  // The decided state's own rows of this sample, unless it is a glitch.
  if (scorers_[state] && within_cap_[state] && scorers_[state]->whitened_A().rows() > 0) {
    information_[state].add(scorers_[state]->whitened_A(), scorers_[state]->whitened_b());
    changed(state);
  }
}

void StreamEngine::changed(std::size_t state) {
  estimate_cache_[state].reset();
  estimates_cache_.reset();
}

const GlobalEstimate& StreamEngine::cached_estimate(std::size_t state) const {
  std::optional<GlobalEstimate>& cached = estimate_cache_.at(state);
  if (cached) return *cached;
  GlobalEstimate e = information_[state].estimate();
  if (e.identifiable)
    for (std::size_t j = 0; j < globals_[state].size(); ++j)
      e.within_bounds = e.within_bounds && within_bounds(setup_.estimation, globals_[state][j],
                                                         e.value(static_cast<Eigen::Index>(j)));
  cached = std::move(e);
  return *cached;
}

const StreamStep& StreamEngine::push(const PoseMatrix& pose) {
  step_.sample = samples_++;
  if (!noise_) {
    warm_up_.push_back(pose);
    if (warm_up_.size() < setup_.warm_up) {
      step_.warming_up = true;
      return step_;
    }
    if (!finish()) {  // too little to estimate from: keep buffering, within bounds
      if (warm_up_.size() >= kWarmUpLimit * std::max<std::size_t>(setup_.warm_up, 1))
        throw NotIdentifiable("the pose noise cannot be estimated from the first " +
                              std::to_string(warm_up_.size()) +
                              " samples; give it in the task config under noise: "
                              "{position_std, orientation_std}");
      step_.warming_up = true;
      return step_;
    }
  } else {
    score(pose);
  }
  step_.warming_up = false;
  step_.state = *decided_;
  step_.posterior = filter_.posterior();
  return step_;
}

bool StreamEngine::finish() {
  if (noise_) return true;
  if (warm_up_.empty()) return false;
  const std::vector<std::vector<PoseMatrix>> inputs{warm_up_};
  PoseNoise noise = estimate_pose_noise(inputs);
  if (noise.samples == 0) return false;
  noise.position_std = std::max(noise.position_std, kNoiseFloor);
  noise.orientation_std = std::max(noise.orientation_std, kNoiseFloor);
  noise_estimated_ = true;
  start(noise);
  for (const PoseMatrix& p : warm_up_) score(p);
  warm_up_.clear();
  warm_up_.shrink_to_fit();
  step_.warming_up = false;
  step_.state = *decided_;
  step_.posterior = filter_.posterior();
  return true;
}

GlobalEstimate StreamEngine::state_estimate(std::size_t state) const {
  return cached_estimate(state);
}

const std::vector<std::string>& StreamEngine::global_names(std::size_t state) const {
  return globals_.at(state);
}

std::map<std::string, ParameterEstimate> StreamEngine::estimates() const {
  if (estimates_cache_) return *estimates_cache_;
  std::map<std::string, ParameterEstimate> out;
  for (std::size_t s = 0; s < setup_.states.size(); ++s) {
    if (setup_.states[s].contacts.empty()) continue;
    const GlobalEstimate& e = cached_estimate(s);
    if (!e.identifiable || !e.within_bounds) continue;
    for (std::size_t j = 0; j < globals_[s].size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      if (!(e.std(jj) <= setup_.max_std)) continue;
      const auto it = out.find(globals_[s][j]);
      if (it == out.end() || e.std(jj) < it->second.std)
        out[globals_[s][j]] = {e.value(jj), e.std(jj), setup_.states[s].name};
    }
  }
  estimates_cache_ = out;
  return out;
}

}  // namespace contactid::stream
