// Ticks a BehaviorTree.CPP 4 XML tree the way arbor's `run-tree` ticks an engine-only tree:
// one tick a control period, until the root finishes or a tick limit, and records every
// status change twice: BT.CPP's own FileLogger2 `.btlog`, and a JSON file naming the tick in
// which each change happened. `tools/btcpp-check/run.sh` builds it against a BT.CPP source
// tree; `tests/btcpp.rs` compares arbor's run with what it wrote.
//
// BT.CPP's Sleep, Delay and Timeout run on wall-clock timers where arbor's run on the context
// clock, so tick k starts at k·(period + slack) of wall time: a timer of n periods started in
// one tick has fired by the n-th tick after it (slack·n of margin) and not by the (n-1)-th
// (period − slack·(n−1) of margin), for n up to period / slack.
//
// usage: btcpp-check TREE.xml PERIOD_MS MAX_TICKS OUT.btlog OUT.json

#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/loggers/abstract_logger.h>
#include <behaviortree_cpp/loggers/bt_file_logger_v2.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace
{
struct Change
{
  long tick;
  uint16_t uid;
  BT::NodeStatus from;
  BT::NodeStatus to;
};

// A change made between two ticks (a Timeout's timer halting its child) belongs to the next
// tick: arbor, ticking on its clock, makes it there.
class TickLogger : public BT::StatusChangeLogger
{
public:
  explicit TickLogger(BT::TreeNode* root) : BT::StatusChangeLogger(root)
  {
    enableTransitionToIdle(true);
  }
  void callback(BT::Duration, const BT::TreeNode& node, BT::NodeStatus from,
                BT::NodeStatus to) override
  {
    const std::scoped_lock lock(mutex);
    long t = tick.load();
    if(!in_tick.load())
    {
      t += 1;
    }
    changes.push_back({ t, node.UID(), from, to });
  }
  void flush() override {}

  std::atomic<long> tick{ 0 };
  std::atomic<bool> in_tick{ false };
  std::mutex mutex;
  std::vector<Change> changes;
};

std::string json_str(const std::string& s)
{
  std::string o = "\"";
  for(char c : s)
  {
    if(c == '"' || c == '\\')
    {
      o += '\\';
    }
    o += c;
  }
  return o + "\"";
}
}  // namespace

int main(int argc, char** argv)
{
  if(argc != 6)
  {
    std::fprintf(stderr, "usage: %s TREE.xml PERIOD_MS MAX_TICKS OUT.btlog OUT.json\n", argv[0]);
    return 2;
  }
  const std::string xml_path = argv[1];
  const long period_ms = std::stol(argv[2]);
  const long max_ticks = std::stol(argv[3]);
  const auto period = std::chrono::milliseconds(period_ms);
  const auto slack = std::chrono::microseconds(1000);

  BT::BehaviorTreeFactory factory;
  factory.registerBehaviorTreeFromFile(xml_path);
  auto tree = factory.createTree("MainTree");

  std::vector<std::string> nodes;
  BT::applyRecursiveVisitor(tree.rootNode(), [&](BT::TreeNode* n) {
    std::ostringstream o;
    o << "{\"uid\":" << n->UID() << ",\"id\":" << json_str(n->registrationName())
      << ",\"path\":" << json_str(n->fullPath()) << "}";
    nodes.push_back(o.str());
  });

  BT::FileLogger2 btlog(tree, argv[4]);
  TickLogger log(tree.rootNode());

  const auto t0 = std::chrono::steady_clock::now();
  BT::NodeStatus status = BT::NodeStatus::RUNNING;
  long ticks = 0;
  while(status == BT::NodeStatus::RUNNING && ticks < max_ticks)
  {
    std::this_thread::sleep_until(t0 + ticks * (period + slack));
    ticks += 1;
    log.tick = ticks;
    log.in_tick = true;
    status = tree.tickExactlyOnce();
    log.in_tick = false;
  }
  if(status == BT::NodeStatus::RUNNING)
  {
    log.in_tick = true;
    tree.haltTree();
    log.in_tick = false;
  }
  // FileLogger2's writer thread drains its queue every 10 ms; one destroyed before it has can
  // drop the last changes (seen with one-tick trees), so give it time first.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  btlog.flush();

  std::ofstream out(argv[5]);
  out << "{\"btcpp\":" << json_str(BTCPP_LIBRARY_VERSION) << ",\"period_ms\":" << period_ms
      << ",\"status\":" << json_str(BT::toStr(status)) << ",\"ticks\":" << ticks
      << ",\n\"nodes\":[";
  for(size_t i = 0; i < nodes.size(); i++)
  {
    out << (i ? ",\n  " : "\n  ") << nodes[i];
  }
  out << "],\n\"changes\":[";
  const std::scoped_lock lock(log.mutex);
  for(size_t i = 0; i < log.changes.size(); i++)
  {
    const auto& c = log.changes[i];
    out << (i ? ",\n  " : "\n  ") << "[" << c.tick << "," << c.uid << ","
        << json_str(BT::toStr(c.from)) << "," << json_str(BT::toStr(c.to)) << "]";
  }
  out << "]}\n";
  return 0;
}
