// A model file keeps the constraint statistics (format version 3): loading
// it gives the constraint model learning the task gives, without counting
// again; older files count; statistics that do not fit are an input error.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/util/error.hpp"
#include "tests/random_text.hpp"

namespace precon {
namespace {

using nlohmann::json;

// `j` as a model file again, with a checksum made for it.
std::string file_of(json j) {
  j.erase("checksum");
  j["checksum"] = detail::model_checksum(j.dump());
  return j.dump(2);
}

std::string error_of(const std::string& text) {
  try {
    (void)load_model(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RC_GTEST_PROP(ModelStatistics, ALoadedModelHasItsTasksStatisticsAndConstraints, ()) {
  Model fresh = test::learn_model(*test::random_demonstrations());
  RC_ASSERT(fresh.constraint_statistics() == nullptr);
  Model loaded = load_model(save_model(fresh), "m.json");
  RC_ASSERT(loaded.constraint_statistics() != nullptr);
  RC_ASSERT(*loaded.constraint_statistics() == Constraints::count(fresh));
  ConstraintOptions options;
  options.confidence = Amount(*rc::gen::inRange<std::int64_t>(1, 100), 100);
  RC_ASSERT(explain_json(loaded, Constraints::learn(loaded, options)) ==
            explain_json(fresh, Constraints::learn(fresh, options)));
}

RC_GTEST_PROP(ModelStatistics, AVersion2FileCountsThemAgainAlike, ()) {
  Model fresh = test::learn_model(*test::random_demonstrations());
  json j = json::parse(save_model(fresh));
  j.erase("constraint_statistics");
  j["version"] = 2;
  Model old = load_model(file_of(j), "m.json");
  RC_ASSERT(old.constraint_statistics() == nullptr);
  RC_ASSERT(explain_json(old, Constraints::learn(old)) ==
            explain_json(fresh, Constraints::learn(fresh)));
}

TEST(ModelStatistics, StatisticsThatDoNotFitAreAnInputError) {
  json j = json::parse(save_model(test::learn_model("a b c\na c b\na b c b\n")));
  auto tampered = [&](auto change) {
    json copy = j;
    change(copy["constraint_statistics"]);
    return error_of(file_of(copy));
  };
  EXPECT_EQ(error_of(file_of(j)), "");
  EXPECT_NE(
      tampered([](json& s) { s["instances"].erase(0); }).find("constraint_statistics"),
      std::string::npos);
  EXPECT_NE(tampered([](json& s) {
              s["pairs"].push_back({0, 9, 1, 0});
            }).find("a pair of unknown instances"),
            std::string::npos);
  EXPECT_NE(tampered([](json& s) {
              s["pairs"].push_back({0, 1, 7, 0});
            }).find("more demonstrations than there are"),
            std::string::npos);
  EXPECT_NE(tampered([](json& s) {
              s["instances"][0]["amounts"][0]["count"] = 1;
            }).find("every demonstration of an instance has amounts"),
            std::string::npos);
  EXPECT_NE(tampered([](json& s) { s["demonstrations"] = 4; }).find("demonstrations"),
            std::string::npos);
  EXPECT_NE(
      tampered([](json& s) { s["count_votes"] = "x"; }).find("malformed model file"),
      std::string::npos);
}

}  // namespace
}  // namespace precon
