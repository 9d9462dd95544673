// A component group gives the same answers whatever its transport: the in-process LocalGroup
// and a NodeGroup on a `lifeline node` process (which hosts a LocalGroup of its own), given
// the same members and the same inputs, call after call (Jacobi and fresh Gauss-Seidel calls,
// a set input), return the same outputs bit for bit, checked against the closed forms of the
// test FMUs; and they report a discard and a failure the same way.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cluster.h"
#include "component_group.h"
#include "local_group.h"
#include "node_group.h"
#include "node_process.h"

namespace fs = std::filesystem;
namespace dds = lifeline::dds;
namespace m = lifeline::master;

namespace {

m::MemberSpec member(const std::string& instance, const std::string& fmu,
                     std::vector<std::pair<std::string, std::string>> parameters) {
  m::MemberSpec s;
  s.instance = instance;
  s.fmu_file = fs::path(LIFELINE_FMU_DIR) / (fmu + ".fmu");
  s.fmu = m::Fmu::load(s.fmu_file);
  s.parameters = std::move(parameters);
  return s;
}

// decay (x = x0 e^{-k t}) feeding copy's u_real (y = u, for each type); copy's Integer and
// Boolean inputs are given by the caller.
m::GroupSpec chain() {
  m::GroupSpec g;
  g.members.push_back(member("decay", "exp_decay", {{"k", "2"}, {"x0", "3"}}));
  g.members.back().out_real = {0};
  m::MemberSpec copy = member("copy", "feedthrough", {});
  copy.in_real = {0};
  copy.in_int = {1};
  copy.in_bool = {2};
  copy.out_real = {4};
  copy.out_int = {5};
  copy.out_bool = {6};
  g.members.push_back(std::move(copy));
  g.links.push_back({false, 0, 0, 0, 1});  // decay.x -> copy.u_real
  return g;
}

// One group of each kind, made from the same spec: the local one here, the other on a node.
struct TwoGroups {
  explicit TwoGroups(const m::GroupSpec& spec)
      : run(dds::new_run_id()),
        domain(dds::Participant::domain_for(run)),
        cluster(run, domain, dds::run_tag(run)) {
    local = std::make_unique<m::LocalGroup>(spec, [](const m::FmuLogMessage&) {});
    nodes.spawn(std::string(LIFELINE_BIN_DIR) + "/lifeline", "g", domain, dds::run_tag(run));
    remote = cluster.make_group("g", spec, 10'000'000'000, [](const m::FmuLogMessage&) {});
  }
  std::vector<m::ComponentGroup*> both() { return {local.get(), remote.get()}; }
  std::uint64_t run;
  int domain;
  dds::NodeProcesses nodes;
  dds::Cluster cluster;
  std::unique_ptr<m::ComponentGroup> local, remote;
};

// Set up, then out of initialisation mode: ready to step.
void initialise(m::ComponentGroup& group, int members) {
  group.set_up(0.0, 1.0);
  for (int i = 0; i < members; ++i) group.add(i);
  group.start(m::Act::exit_init, -1, 0, false);
  ASSERT_FALSE(group.finish().failed);
}

bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

constexpr std::int64_t h_ns = 100'000'000;  // 0.1 s

TEST(ComponentGroup, LocalAndNodeGroupsGiveTheSameOutputsForTheSameInputs) {
  TwoGroups g(chain());
  for (m::ComponentGroup* group : g.both()) initialise(*group, 2);
  EXPECT_TRUE(same_bits(g.local->real_outputs(), g.remote->real_outputs()));
  EXPECT_EQ(g.local->real_outputs()[0], 3.0);  // x0
  for (std::int64_t k = 0; k < 10; ++k) {
    const bool fresh = k % 2 == 0;  // Gauss-Seidel on even steps, Jacobi on odd ones
    if (k == 5)
      for (m::ComponentGroup* group : g.both()) group->set_real(1, 0, -1.0);  // overridden
    for (m::ComponentGroup* group : g.both()) {
      group->real_inputs()[0] = 0.5 * static_cast<double>(k);  // copy.u_real, unless fresh
      group->integer_inputs()[0] = static_cast<int>(k);
      group->integer_inputs()[1] = static_cast<int>(k % 3 == 0);
      group->add(0, h_ns);
      group->add(1, h_ns);
      group->start(m::Act::step, k, k * h_ns, fresh);
    }
    const m::CallResult& a = g.local->finish();
    const m::CallResult& b = g.remote->finish();
    SCOPED_TRACE(k);
    ASSERT_FALSE(a.failed) << a.message;
    ASSERT_FALSE(b.failed) << b.message;
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.discarded, -1);
    EXPECT_EQ(b.discarded, -1);
    EXPECT_TRUE(same_bits(g.local->real_outputs(), g.remote->real_outputs()));
    ASSERT_EQ(g.local->integer_outputs().size(), 2u);
    EXPECT_TRUE(std::equal(g.local->integer_outputs().begin(), g.local->integer_outputs().end(),
                           g.remote->integer_outputs().begin()));
    // Against the closed form: x after the step, and copy's y from its inputs (fresh: the new
    // x over the link).
    const double t = 0.1 * static_cast<double>(k + 1);
    const auto y = g.local->real_outputs();
    EXPECT_NEAR(y[0], 3.0 * std::exp(-2.0 * t), 1e-12);
    EXPECT_EQ(y[1], fresh ? y[0] : 0.5 * static_cast<double>(k));
    EXPECT_EQ(g.local->integer_outputs()[0], k);
    EXPECT_EQ(g.local->integer_outputs()[1], k % 3 == 0 ? 1 : 0);
  }
}

TEST(ComponentGroup, ASetInputReachesTheMemberOnEitherTransport) {
  m::GroupSpec spec;
  spec.members.push_back(member("copy", "feedthrough", {}));
  spec.members.back().out_real = {4};
  spec.members.back().out_int = {5};
  spec.members.back().out_bool = {6};
  TwoGroups g(spec);  // copy's inputs are connected to nothing: only a set reaches them
  for (m::ComponentGroup* group : g.both()) {
    initialise(*group, 1);
    group->set_real(0, 0, 2.5);
    group->set_integer(0, 1, -7, false);
    group->set_integer(0, 2, 1, true);
    group->add(0, h_ns);
    group->start(m::Act::step, 0, 0, false);
    const m::CallResult& r = group->finish();
    ASSERT_FALSE(r.failed) << r.message;
    EXPECT_EQ(group->real_outputs()[0], 2.5);
    EXPECT_EQ(group->integer_outputs()[0], -7);
    EXPECT_EQ(group->integer_outputs()[1], 1);
  }
}

// Jacobi calls: the member that discarded is named with its status, and the others still
// step; a member that fails is named, with the FMU's message.
TEST(ComponentGroup, DiscardsAndFailuresAreReportedTheSameWay) {
  m::GroupSpec spec;
  spec.members.push_back(member("odd", "discard_at", {{"t_discard", "0.3"}}));
  spec.members.back().out_real = {0};
  spec.members.push_back(member("broken", "error_at", {{"t_error", "0.3"}}));
  spec.members.push_back(member("decay", "exp_decay", {{"k", "1"}, {"x0", "1"}}));
  spec.members.back().out_real = {0};
  TwoGroups g(spec);
  std::vector<std::string> failures;
  std::vector<double> last_times;
  for (m::ComponentGroup* group : g.both()) {
    initialise(*group, 3);
    for (std::int64_t k = 0; k < 4; ++k) {
      SCOPED_TRACE(k);
      group->add(0, h_ns);
      if (k < 3) group->add(1, h_ns);  // broken fails at its step from 0.3: left out there
      group->add(2, h_ns);
      group->start(m::Act::step, k, k * h_ns, false);
      const m::CallResult& r = group->finish();
      ASSERT_FALSE(r.failed) << r.message;
      EXPECT_EQ(r.discarded, k < 3 ? -1 : 0);
      EXPECT_EQ(r.status, k < 3 ? fmi2OK : fmi2Discard);
      EXPECT_NEAR(group->real_outputs()[1], std::exp(-0.1 * static_cast<double>(k + 1)), 1e-12);
      if (k < 3) continue;
      EXPECT_TRUE(r.terminated);  // discard_at's default
      ASSERT_TRUE(r.last_successful_time.has_value());
      last_times.push_back(*r.last_successful_time);
    }
    group->add(1, h_ns);  // broken, at its step from 0.3
    group->start(m::Act::step, 4, 3 * h_ns, false);
    const m::CallResult& r = group->finish();
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.failed_member, 1);
    failures.push_back(r.message);
  }
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_NE(failures[0].find("the model broke"), std::string::npos) << failures[0];
  EXPECT_EQ(failures[0], failures[1]);
  ASSERT_EQ(last_times.size(), 2u);
  EXPECT_EQ(last_times[0], last_times[1]);
}

}  // namespace
