// A BehaviorTree.CPP v4 action node that performs a precon task live: at
// each tick it tells `precon serve` what the helper was seen doing, asks it
// for the robot's next step, does that step and records it. Unlike the
// static tree of `precon graph --format btcpp`, it re-plans after every
// helper step (docs/formats.md, "BehaviorTree.CPP"; docs/protocol.md).
//
// Not built by precon's CMake: BehaviorTree.CPP is not a Debian package.
// Build it against an installed BehaviorTree.CPP 4 and nlohmann-json:
//   c++ -std=c++17 precon_task_node.cpp -o precon_live \
//       $(pkg-config --cflags --libs behaviortree_cpp)
// and run it as `./precon_live TASK.yaml` with `precon` on the PATH.
#include <behaviortree_cpp/bt_factory.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// `precon serve TASK` as a child process: one JSON request per line in,
// one reply per line out.
class PreconServer {
 public:
  explicit PreconServer(const std::string& task) {
    int to_child[2], from_child[2];
    if (::pipe(to_child) != 0 || ::pipe(from_child) != 0)
      throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(to_child[0], STDIN_FILENO);
      ::dup2(from_child[1], STDOUT_FILENO);
      ::close(to_child[1]);
      ::close(from_child[0]);
      ::execlp("precon", "precon", "serve", task.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    in_ = ::fdopen(to_child[1], "w");
    out_ = ::fdopen(from_child[0], "r");
  }
  ~PreconServer() {
    if (in_ != nullptr) std::fclose(in_);  // end of input ends serve
    if (out_ != nullptr) std::fclose(out_);
    if (pid_ > 0) ::waitpid(pid_, nullptr, 0);
  }
  PreconServer(const PreconServer&) = delete;
  PreconServer& operator=(const PreconServer&) = delete;

  nlohmann::json request(const nlohmann::json& r) {
    std::string line = r.dump() + "\n";
    if (std::fputs(line.c_str(), in_) == EOF || std::fflush(in_) != 0)
      throw std::runtime_error("precon serve is gone");
    std::string reply;
    for (int c; (c = std::fgetc(out_)) != EOF && c != '\n';)
      reply += static_cast<char>(c);
    if (reply.empty()) throw std::runtime_error("precon serve did not reply");
    nlohmann::json j = nlohmann::json::parse(reply);
    if (!j.value("ok", false))
      throw std::runtime_error(j.value("error", "request failed"));
    return j;
  }

 private:
  pid_t pid_ = -1;
  FILE* in_ = nullptr;
  FILE* out_ = nullptr;
};

// What the robot can do and what it sees: replace these with the robot's
// skills and its perception of the person working with it.
struct Robot {
  // Does `behavior` with `amount` ("2", "0.5", "1/3"); false if it failed.
  std::function<bool(const std::string& behavior, const std::string& amount)> perform =
      [](const std::string& behavior, const std::string& amount) {
        std::cout << "robot: " << behavior << "(" << amount << ")\n";
        return true;
      };
  // The steps the helper was seen doing since the last call ("E(1)").
  std::function<std::vector<std::string>()> helper_steps = [] {
    return std::vector<std::string>{};
  };
};

std::string amount_text(const nlohmann::json& amount) {
  return amount.is_string() ? amount.get<std::string>() : amount.dump();
}

// <PreconTask task="cookies.yaml"/>: RUNNING while steps remain, SUCCESS
// when the task is done, FAILURE when it diverged, got stuck, or a step
// failed.
class PreconTask : public BT::StatefulActionNode {
 public:
  PreconTask(const std::string& name, const BT::NodeConfig& config, Robot robot)
      : BT::StatefulActionNode(name, config), robot_(std::move(robot)) {}

  static BT::PortsList providedPorts() {
    return {BT::InputPort<std::string>("task", "precon task or model file")};
  }

  BT::NodeStatus onStart() override {
    auto task = getInput<std::string>("task");
    if (!task) throw BT::RuntimeError("PreconTask: missing port [task]: ", task.error());
    server_ = std::make_unique<PreconServer>(task.value());
    return onRunning();
  }

  BT::NodeStatus onRunning() override {
    // What the person did first: precon re-plans around it.
    for (const std::string& step : robot_.helper_steps())
      server_->request({{"op", "record"}, {"step", step}, {"actor", "helper"}});
    nlohmann::json next = server_->request({{"op", "next"}});
    if (next["step"].is_null()) {
      std::string outcome = next.value("outcome", "");
      server_.reset();
      return outcome == "done" ? BT::NodeStatus::SUCCESS : BT::NodeStatus::FAILURE;
    }
    std::string behavior = next["step"]["behavior"];
    std::string amount = amount_text(next["step"]["amount"]);
    if (!robot_.perform(behavior, amount)) return BT::NodeStatus::FAILURE;
    server_->request({{"op", "record"}, {"step", next["step"]}, {"actor", "robot"}});
    return BT::NodeStatus::RUNNING;
  }

  void onHalted() override { server_.reset(); }

 private:
  Robot robot_;
  std::unique_ptr<PreconServer> server_;
};

const char* kTree = R"(
<root BTCPP_format="4" main_tree_to_execute="Live">
  <BehaviorTree ID="Live">
    <PreconTask task="{task}"/>
  </BehaviorTree>
</root>)";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: precon_live TASK\n";
    return 2;
  }
  BT::BehaviorTreeFactory factory;
  Robot robot;
  factory.registerBuilder<PreconTask>(
      "PreconTask", [robot](const std::string& name, const BT::NodeConfig& config) {
        return std::make_unique<PreconTask>(name, config, robot);
      });
  BT::Tree tree = factory.createTreeFromText(kTree);
  tree.rootBlackboard()->set("task", std::string(argv[1]));
  BT::NodeStatus status = tree.tickWhileRunning();
  std::cout << "task: " << BT::toStr(status) << "\n";
  return status == BT::NodeStatus::SUCCESS ? 0 : 1;
}
