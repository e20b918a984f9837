#pragma once
// A network namespace made for the chaos run (root only): a veth pair joins it to the test's
// namespace, the master listens inside it, and the link between them can be degraded (delay
// and loss with `tc netem`, or, on kernels without netem, a `tc tbf` link so slow that packets
// queue and are dropped) or cut. Everything is removed when the object goes away.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace tessera::chaos {

class NetworkNamespace {
 public:
  NetworkNamespace() {
    const int id = static_cast<int>(::getpid() % 50000);
    name_ = fmt::format("tessera-chaos-{}", id);
    host_ = fmt::format("tch{}", id);
    inner_ = fmt::format("tci{}", id);
    const int subnet = id % 250 + 1;
    hostAddress_ = fmt::format("10.213.{}.1", subnet);
    innerAddress_ = fmt::format("10.213.{}.2", subnet);
    ready_ = run("ip netns add {}", name_) &&
             run("ip link add {} type veth peer name {}", host_, inner_) &&
             run("ip link set {} netns {}", inner_, name_) &&
             run("ip addr add {}/30 dev {}", hostAddress_, host_) &&
             run("ip link set {} up", host_) &&
             run("ip netns exec {} ip addr add {}/30 dev {}", name_, innerAddress_, inner_) &&
             run("ip netns exec {} ip link set {} up", name_, inner_) &&
             run("ip netns exec {} ip link set lo up", name_);
    netem_ = ready_ && qdisc("netem delay 1ms");
    heal();
  }
  ~NetworkNamespace() {
    run("ip link del {}", host_);
    run("ip netns del {}", name_);
  }
  NetworkNamespace(const NetworkNamespace&) = delete;
  NetworkNamespace& operator=(const NetworkNamespace&) = delete;

  bool ready() const { return ready_; }
  bool netem() const { return netem_; }
  const std::string& name() const { return name_; }
  // Where the master listens, seen from the test's namespace.
  const std::string& innerAddress() const { return innerAddress_; }

  // Packets both ways are delayed by about `delayMs` and `lossPercent` of them dropped.
  bool degrade(int delayMs, int lossPercent) {
    if (netem_)
      return qdisc(
          fmt::format("netem delay {}ms {}ms loss {}%", delayMs, delayMs / 4, lossPercent));
    // 256 kbit/s with a queue of `delayMs`: packets wait, and those beyond the queue are lost.
    return qdisc(fmt::format("tbf rate 256kbit burst 4kb latency {}ms", delayMs));
  }
  // No packet passes until heal().
  bool cut() { return run("ip link set {} down", host_); }
  void heal() {
    run("ip link set {} up", host_);
    run("tc qdisc del dev {} root", host_);
    run("ip netns exec {} tc qdisc del dev {} root", name_, inner_);
  }

 private:
  bool qdisc(const std::string& spec) {
    return run("tc qdisc replace dev {} root {}", host_, spec) &&
           run("ip netns exec {} tc qdisc replace dev {} root {}", name_, inner_, spec);
  }

  template <typename... Args>
  static bool run(fmt::format_string<Args...> format, Args&&... args) {
    const std::string command =
        fmt::format(format, std::forward<Args>(args)...) + " >/dev/null 2>&1";
    return std::system(command.c_str()) == 0;
  }

  std::string name_, host_, inner_, hostAddress_, innerAddress_;
  bool ready_ = false, netem_ = false;
};

}  // namespace tessera::chaos
