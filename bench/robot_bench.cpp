// ns per call of the robot model beside Orocos KDL computing the same on the same configurations,
// in the same process: forward kinematics, inverse kinematics, Jacobian, inverse dynamics (RNE) and
// the joint-space inertia matrix of Corke's puma560. Ends with a table of both and their ratio.
// (Our IK returns all eight closed-form solutions; KDL's LMA solver iterates to one from a nearby
// seed.) Run with --benchmark_repetitions=N to take the best of N.
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace {

using workcell::robot::Joints;
using workcell::robot::kJoints;

constexpr std::size_t kConfigurations = 1024;

struct Fixture {
  workcell::robot::RobotModel model = workcell::robot::load_robot(workcell::robot::resolve_robot("puma560"));
  workcell::robot::Kinematics kin{model};
  workcell::robot::Dynamics dyn{model, rigid()};
  KDL::Chain chain;
  std::vector<Joints> q, qd, qdd, seed;
  std::vector<workcell::robot::Pose> pose;
  std::vector<KDL::JntArray> kq, kqd, kqdd, kseed;
  std::vector<KDL::Frame> kpose;

  static workcell::robot::DynamicsOptions rigid() {
    workcell::robot::DynamicsOptions o;
    o.motor_inertia = o.friction = false;  // what KDL computes
    return o;
  }

  Fixture() {
    for (std::size_t i = 0; i < kJoints; ++i) {
      const auto& j = model.joints[i];
      const auto& l = (*model.links)[i];
      const KDL::RigidBodyInertia inertia(l.mass, KDL::Vector(l.com.x(), l.com.y(), l.com.z()),
                                          KDL::RotationalInertia(l.inertia(0, 0), l.inertia(1, 1), l.inertia(2, 2),
                                                                 l.inertia(0, 1), l.inertia(0, 2), l.inertia(1, 2)));
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(j.a, j.alpha, j.d, 0.0), inertia));
    }
    std::mt19937 rng(1);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    for (std::size_t n = 0; n < kConfigurations; ++n) {
      Joints a, b, c, s;
      for (int i = 0; i < kJoints; ++i) {
        const auto& spec = model.joints[static_cast<std::size_t>(i)];
        a[i] = uniform(spec.lower, spec.upper);
        b[i] = uniform(-2, 2);
        c[i] = uniform(-5, 5);
        s[i] = a[i] + uniform(-0.1, 0.1);
      }
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
      seed.push_back(s);
      pose.push_back(kin.forward(a));
      kq.push_back(to_kdl(a));
      kqd.push_back(to_kdl(b));
      kqdd.push_back(to_kdl(c));
      kseed.push_back(to_kdl(s));
      KDL::Frame f;
      KDL::ChainFkSolverPos_recursive(chain).JntToCart(kq.back(), f);
      kpose.push_back(f);
    }
  }
  static KDL::JntArray to_kdl(const Joints& v) {
    KDL::JntArray a(kJoints);
    a.data = v;
    return a;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

template <typename Call>
void loop(benchmark::State& state, Call&& call) {
  std::size_t n = 0;
  for (auto _ : state) {
    call(n);
    n = (n + 1) % kConfigurations;
  }
}

void register_all() {
  Fixture& f = fixture();
  benchmark::RegisterBenchmark("FK/ours", [&f](benchmark::State& s) {
    loop(s, [&](std::size_t n) { benchmark::DoNotOptimize(f.kin.forward(f.q[n])); });
  });
  benchmark::RegisterBenchmark("FK/KDL", [&f](benchmark::State& s) {
    KDL::ChainFkSolverPos_recursive fk(f.chain);
    KDL::Frame out;
    loop(s, [&](std::size_t n) {
      fk.JntToCart(f.kq[n], out);
      benchmark::DoNotOptimize(out);
    });
  });
  benchmark::RegisterBenchmark("IK/ours", [&f](benchmark::State& s) {
    loop(s, [&](std::size_t n) { benchmark::DoNotOptimize(f.kin.inverse(f.pose[n])); });
  });
  benchmark::RegisterBenchmark("IK/KDL", [&f](benchmark::State& s) {
    KDL::ChainIkSolverPos_LMA ik(f.chain, 1e-10);
    KDL::JntArray out(kJoints);
    loop(s, [&](std::size_t n) {
      ik.CartToJnt(f.kseed[n], f.kpose[n], out);
      benchmark::DoNotOptimize(out.data);
    });
  });
  benchmark::RegisterBenchmark("Jacobian/ours", [&f](benchmark::State& s) {
    loop(s, [&](std::size_t n) { benchmark::DoNotOptimize(f.kin.jacobian(f.q[n])); });
  });
  benchmark::RegisterBenchmark("Jacobian/KDL", [&f](benchmark::State& s) {
    KDL::ChainJntToJacSolver jac(f.chain);
    KDL::Jacobian out(kJoints);
    loop(s, [&](std::size_t n) {
      jac.JntToJac(f.kq[n], out);
      benchmark::DoNotOptimize(out.data);
    });
  });
  benchmark::RegisterBenchmark("RNE/ours", [&f](benchmark::State& s) {
    loop(s, [&](std::size_t n) { benchmark::DoNotOptimize(f.dyn.inverse(f.q[n], f.qd[n], f.qdd[n])); });
  });
  benchmark::RegisterBenchmark("RNE/KDL", [&f](benchmark::State& s) {
    KDL::ChainIdSolver_RNE rne(f.chain, KDL::Vector(0, 0, -9.81));
    KDL::JntArray out(kJoints);
    const KDL::Wrenches none(f.chain.getNrOfSegments(), KDL::Wrench::Zero());
    loop(s, [&](std::size_t n) {
      rne.CartToJnt(f.kq[n], f.kqd[n], f.kqdd[n], none, out);
      benchmark::DoNotOptimize(out.data);
    });
  });
  benchmark::RegisterBenchmark("Inertia/ours", [&f](benchmark::State& s) {
    loop(s, [&](std::size_t n) { benchmark::DoNotOptimize(f.dyn.inertia(f.q[n])); });
  });
  benchmark::RegisterBenchmark("Inertia/KDL", [&f](benchmark::State& s) {
    KDL::ChainDynParam dp(f.chain, KDL::Vector(0, 0, -9.81));
    KDL::JntSpaceInertiaMatrix out(kJoints);
    loop(s, [&](std::size_t n) {
      dp.JntToMass(f.kq[n], out);
      benchmark::DoNotOptimize(out.data);
    });
  });
}

// The console output, then both implementations side by side: CPU time per call, best over
// repetitions (on a shared machine wall-clock time also counts the other processes).
class SideBySide : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      const std::string name = r.benchmark_name();
      const auto slash = name.find('/');
      auto& best = ns_[name.substr(0, slash)][name.substr(slash + 1, name.find('/', slash + 1) - slash - 1)];
      const double t = r.GetAdjustedCPUTime();
      if (best == 0 || t < best) best = t;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-10s %12s %12s %8s\n", "CPU ns", "ours", "KDL", "KDL/ours");
    for (const char* what : {"FK", "IK", "Jacobian", "RNE", "Inertia"}) {
      auto& row = ns_[what];
      std::printf("%-10s %12.1f %12.1f %8.1f\n", what, row["ours"], row["KDL"], row["KDL"] / row["ours"]);
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  SideBySide reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
