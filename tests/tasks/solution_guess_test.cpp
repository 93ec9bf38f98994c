// A solution document as the initial guess of a solve (`torq solve --initial-guess`,
// solve(initial_guess=) in Python): its rows packed back into exactly the decision variables
// they came from, and every size mismatch named by source and field.
#include "torq/tasks/solution_guess.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "tasks/coarse_task.hpp"
#include "torq/common/error.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/trajectory_variables.hpp"

namespace torq {
namespace {

using ::testing::HasSubstr;

/// The shipped ANYmal jump (four point contacts) at 10 knots per second: 21 knots.
Task coarse_anymal_jump() { return test::coarse_task("anymal_jump", 10); }

/// A solution document's q, v, tau and lambda rows, as solution files hold them.
io::Json rows_document(const Trajectory& trajectory) {
  io::Json document = io::Json::object();
  auto rows = [](const std::vector<VectorX<double>>& values) {
    io::Json json = io::Json::array();
    for (const VectorX<double>& row : values) json.push_back(io::to_json(row));
    return json;
  };
  document["q"] = rows(trajectory.q);
  document["v"] = rows(trajectory.v);
  document["tau"] = rows(trajectory.tau);
  document["lambda"] = rows(trajectory.lambda);
  return document;
}

class SolutionGuess : public ::testing::Test {
 protected:
  SolutionGuess() : task_(coarse_anymal_jump()), transcription_(task_.model(), task_.problem) {
    std::mt19937 random(17);
    std::normal_distribution<double> normal;
    x_ = VectorX<double>::NullaryExpr(transcription_.num_variables(),
                                      [&](Eigen::Index) { return normal(random); });
    document_ = rows_document(transcription_.variables().unpack(x_));
  }

  std::string message_of(const io::Json& document) const {
    try {
      solution_as_guess(document, "guess.json", transcription_);
    } catch (const InputError& error) {
      return error.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }

  Task task_;
  Transcription transcription_;
  VectorX<double> x_;
  io::Json document_;
};

TEST_F(SolutionGuess, RowsPackBackIntoTheVariablesTheyCameFrom) {
  ASSERT_EQ(transcription_.variables().num_knots(), 21);
  ASSERT_EQ(document_["lambda"][0].size(), 12u);  // four point contacts
  EXPECT_EQ(solution_as_guess(document_, "guess.json", transcription_), x_);
  // Through a file's text too (JSON keeps every double's 17 digits).
  const io::Json reread = io::parse_json_text(io::to_text(document_), "guess.json");
  EXPECT_EQ(solution_as_guess(reread, "guess.json", transcription_), x_);
}

TEST_F(SolutionGuess, SizeMismatchesNameTheSourceAndTheField) {
  io::Json fewer_knots = document_;
  fewer_knots["q"].erase(fewer_knots["q"].size() - 1);
  EXPECT_THAT(message_of(fewer_knots),
              HasSubstr("guess.json: q: expected 21 rows (the task has 21 knots), got 20 rows"));
  io::Json short_row = document_;
  short_row["tau"][3].erase(0);
  EXPECT_THAT(message_of(short_row), HasSubstr("guess.json: tau[3]"));
  io::Json no_lambda = document_;
  no_lambda.erase("lambda");
  EXPECT_THAT(message_of(no_lambda), HasSubstr("guess.json: lambda: missing"));
  io::Json not_a_number = document_;
  not_a_number["v"][0][0] = "fast";
  EXPECT_THAT(message_of(not_a_number), HasSubstr("guess.json: v[0]"));
  EXPECT_THAT(message_of(io::Json::array()), HasSubstr("guess.json: expected a solution object"));
}

TEST_F(SolutionGuess, AMissingFileIsAMissingFileError) {
  EXPECT_THROW(read_solution_start("/nonexistent/solution.json", transcription_), MissingFileError);
}

}  // namespace
}  // namespace torq
