// What loopback_config() does to this process's sockets (docs/dds.md, Confinement).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"
#include "workcell/dds/participant.hpp"

using namespace workcell;

namespace {

struct Bound {
  std::string address;  // hex, the kernel's byte order: "0100007F" is 127.0.0.1
  unsigned long port = 0;
};

// The IPv4 UDP sockets this process holds, from /proc/net/udp and this process's descriptors.
std::vector<Bound> own_udp_sockets() {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code error;
    const std::string target = std::filesystem::read_symlink(fd.path(), error).string();
    if (!error && target.starts_with("socket:[")) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<Bound> sockets;
  std::ifstream table("/proc/net/udp");
  std::string line;
  std::getline(table, line);  // the heading
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
    const std::size_t colon = local.find(':');
    if (inodes.contains(inode))
      sockets.push_back({local.substr(0, colon), std::stoul(local.substr(colon + 1), nullptr, 16)});
  }
  return sockets;
}

}  // namespace

TEST(DdsConfinement, SocketsAreOnLoopbackOrReceiveOnlyAndNoneIsForMulticast) {
  const std::size_t before = own_udp_sockets().size();
  const std::uint32_t domain = dds::test::domain_for_this_process();
  dds::Participant participant(domain);
  const auto sockets = own_udp_sockets();
  // Cyclone 0.10 binds its receive sockets to the wildcard and sends from one bound to the chosen
  // interface: with its default configuration, the host's network address, and a socket on the
  // discovery multicast port 7400 + 250·domain.
  ASSERT_GT(sockets.size(), before);
  int loopback = 0;
  for (const Bound& b : sockets) {
    EXPECT_TRUE(b.address == "0100007F" || b.address == "00000000") << b.address;
    EXPECT_NE(b.port, 7400 + 250 * domain);
    loopback += b.address == "0100007F";
  }
  EXPECT_GE(loopback, 1);
}
