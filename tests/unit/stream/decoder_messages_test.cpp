// The decoder's shape errors name the function that was called: the
// streaming filter and the offline segmentation reach the same check from
// state_posteriors and from decode_states, and a message naming the other
// one sends the reader to the wrong call.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "contactid/segment/state_decoder.hpp"

namespace contactid {
namespace {

DecoderNetwork two_states() {
  DecoderNetwork network;
  network.states = {"free", "contact"};
  network.allowed = {{0, 1}, {1, 0}};
  return network;
}

// The message of the invalid_argument `call` throws; empty when none.
template <typename Call>
std::string message_of(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(DecoderMessages, StatePosteriorsNamesItselfWhenScoresDoNotMatchTheNetwork) {
  const Eigen::MatrixXd three_columns = Eigen::MatrixXd::Zero(4, 3);
  const std::string message =
      message_of([&] { (void)state_posteriors(three_columns, two_states()); });
  EXPECT_EQ(message, "state_posteriors: scores and network do not match");
}

TEST(DecoderMessages, DecodeStatesNamesItselfWhenScoresDoNotMatchTheNetwork) {
  const Eigen::MatrixXd three_columns = Eigen::MatrixXd::Zero(4, 3);
  const std::string message = message_of([&] { (void)decode_states(three_columns, two_states()); });
  EXPECT_EQ(message, "decode_states: scores and network do not match");
}

TEST(DecoderMessages, MatchingShapesThrowNothing) {
  const Eigen::MatrixXd two_columns = Eigen::MatrixXd::Zero(4, 2);
  EXPECT_EQ(message_of([&] { (void)state_posteriors(two_columns, two_states()); }), "");
  EXPECT_EQ(message_of([&] { (void)decode_states(two_columns, two_states()); }), "");
}

}  // namespace
}  // namespace contactid
