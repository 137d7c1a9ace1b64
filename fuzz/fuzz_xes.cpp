// Fuzzes XES event logs (plain or gzipped, the options varied by the input
// size). The oracle is the specification, not a second parser:
//   - a text the reader rejects throws an InputError (with its file), never
//     another exception;
//   - a text it accepts learns and executes; its demonstrations, written
//     again by the XES writer (precon's export, formats/xes/xes_writer.cpp),
//     read back to the same model: what was read is what XES says was there;
//   - reading in two chunks, cut anywhere, gives what reading at once gives
//     (the same log or the same error at the same place): the stream has no
//     seams.
// Nothing else is allowed: no crash, no hang.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "formats/event_log/log_export.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"

namespace {

// The log as its model file, or the learning error.
std::string outcome(const precon::LoggedTask& logged) {
  try {
    return precon::save_model(precon::Model::learn(precon::LoggedTask(logged)));
  } catch (const precon::Error& e) {
    return std::string("learn error ") + e.what();
  }
}

// The log with the case IDs the writer gives it: a trace without one is
// named by its number (docs/formats.md), so that a tool of the field can
// tell the traces apart; read back, the names are the log's.
std::string with_exported_ids(precon::LoggedTask logged) {
  std::vector<std::string> ids;
  ids.reserve(logged.log.demonstration_count());
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    const std::string_view id = logged.log.case_id(d);
    ids.push_back(id.empty() ? std::to_string(d + 1) : std::string(id));
  }
  logged.log.set_case_ids(ids);
  return outcome(logged);
}

// The text read at once, or the error; only InputErrors may come out.
// `exported`: the model the log's export must read back to.
std::string read_at_once(std::string_view text, const precon::LogReadOptions& o,
                         std::shared_ptr<const precon::Model>* model,
                         std::string* exported) {
  precon::LoggedTask logged;
  try {
    logged = precon::parse_xes(text, "fuzz.xes", o);
  } catch (const precon::InputError& e) {
    if (e.where().file != "fuzz.xes") __builtin_trap();  // every error names the file
    return std::string("error ") + e.what();
  } catch (...) {
    __builtin_trap();  // a rejected text is an InputError, nothing else
  }
  std::string out = outcome(logged);
  *exported = with_exported_ids(logged);
  try {
    *model =
        std::make_shared<const precon::Model>(precon::Model::learn(std::move(logged)));
  } catch (const precon::Error&) {
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  precon::LogReadOptions o;
  o.amount_key = size % 2 == 0 ? "cups" : "";
  o.sort_by_time = size % 3 == 0;
  o.lifecycle = static_cast<precon::Lifecycle>(size % 3);
  std::shared_ptr<const precon::Model> model;
  std::string exported;
  std::string whole = read_at_once(text, o, &model, &exported);

  if (model) {
    auto state = precon::execute(model, precon::make_policy("imitate", model), 0);
    if (state.outcome != precon::Outcome::done) __builtin_trap();
    // Written again and read back: the same model. The export writes each
    // step's amount under "amount" and no lifecycle, in the order read.
    std::string again = precon::demonstrations_log(*model, precon::LogFormat::xes);
    precon::LogReadOptions back;
    back.amount_key = "amount";
    std::string reread;
    try {
      reread = outcome(precon::parse_xes(again, "fuzz.xes", back));
    } catch (const precon::Error&) {
      __builtin_trap();  // the writer wrote what the reader refuses
    }
    if (reread != exported) __builtin_trap();
  }

  // Plain text in two chunks, cut where the input's first byte says.
  if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) return 0;
  std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  std::string parts;
  try {
    precon::XesReader reader("fuzz.xes", o);
    reader.feed(text.substr(0, cut));
    reader.feed(text.substr(cut));
    parts = outcome(reader.finish());
  } catch (const precon::InputError& e) {
    parts = std::string("error ") + e.what();
  } catch (...) {
    __builtin_trap();
  }
  if (parts != whole) __builtin_trap();
  return 0;
}
