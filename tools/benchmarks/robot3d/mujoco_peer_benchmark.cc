// robot3d against MuJoCo: the same URDF morphologies, the same time step, the
// same travelling sine on every actuated joint, one core. Prints steps per
// second of each (thread CPU time of the stepping loop: one core, robust
// against other load on the machine) and the ratio robot3d / MuJoCo.
//
//   build/bin/robot3d_mujoco_benchmark [--duration S] [--dt S] [--repeat N]
//                                      [--iterations N] [--min-ratio R] URDF...
//
// --min-ratio R: exit 1 when robot3d is slower than R times MuJoCo on any file
// (the ctest robot3d_faster_than_mujoco, label slow, runs it with R = 1).
//
// MuJoCo loads the URDF (robot3d extension elements stripped) with
// mj_loadXML, which welds the root to the world; the benchmark saves that
// model as MJCF, frees the root with a free joint, adds the ground plane and
// one position servo per actuated joint (force capped at the URDF effort),
// and reloads it. MuJoCo runs with its defaults (Newton solver, Euler).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"
#include "tools/benchmarks/robot3d/peer_loop.h"

namespace {

using robot3d::bench::Result;
using robot3d::bench::Settings;
using robot3d::bench::ThreadSeconds;

// the URDF without robot3d:* elements, with MuJoCo's compiler options
std::string MujocoUrdf(const std::string& path, const std::string& out) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error("cannot read " + path);
  tinyxml2::XMLElement* robot = doc.RootElement();
  for (tinyxml2::XMLElement* e = robot->FirstChildElement(); e != nullptr;) {
    tinyxml2::XMLElement* next = e->NextSiblingElement();
    if (std::string(e->Name()).rfind("robot3d:", 0) == 0) robot->DeleteChild(e);
    e = next;
  }
  robot->DeleteAttribute("xmlns:robot3d");
  tinyxml2::XMLElement* mujoco = doc.NewElement("mujoco");
  tinyxml2::XMLElement* compiler = doc.NewElement("compiler");
  compiler->SetAttribute("discardvisual", "true");
  compiler->SetAttribute("fusestatic", "false");
  compiler->SetAttribute("meshdir", std::filesystem::path(path).parent_path().c_str());
  mujoco->InsertEndChild(compiler);
  robot->InsertFirstChild(mujoco);
  doc.SaveFile(out.c_str());
  return out;
}

struct MujocoModel {
  mjModel* model = nullptr;
  ~MujocoModel() {
    if (model) mj_deleteModel(model);
  }
};

void LoadMujoco(const robot3d::Model& r3d, const std::string& urdf, MujocoModel& out) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "robot3d_mujoco_bench";
  std::filesystem::create_directories(dir);
  char error[1000] = "";
  mjModel* welded = mj_loadXML(MujocoUrdf(urdf, (dir / "model.urdf").string()).c_str(), nullptr,
                               error, sizeof(error));
  if (welded == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + error);
  const std::string mjcf = (dir / "model.xml").string();
  mj_saveLastXML(mjcf.c_str(), welded, error, sizeof(error));
  mj_deleteModel(welded);

  // free root at robot3d's spawn pose, ground plane, servos, time step
  tinyxml2::XMLDocument doc;
  doc.LoadFile(mjcf.c_str());
  tinyxml2::XMLElement* root = doc.RootElement();
  tinyxml2::XMLElement* option = root->FirstChildElement("option");
  if (option == nullptr) option = root->InsertNewChildElement("option");
  robot3d::SimOptions defaults;
  const robot3d::State probe(r3d, defaults);
  const Eigen::Vector3d spawn = probe.placement(robot3d::RobotId{0}).position;
  tinyxml2::XMLElement* world = root->FirstChildElement("worldbody");
  tinyxml2::XMLElement* body = world->FirstChildElement("body");
  body->SetAttribute("pos", (std::to_string(spawn.x()) + " " + std::to_string(spawn.y()) + " " +
                             std::to_string(spawn.z()))
                                .c_str());
  body->InsertFirstChild(doc.NewElement("freejoint"));
  tinyxml2::XMLElement* plane = doc.NewElement("geom");
  plane->SetAttribute("type", "plane");
  plane->SetAttribute("size", "0 0 1");
  world->InsertFirstChild(plane);
  tinyxml2::XMLElement* actuators = root->InsertNewChildElement("actuator");
  for (const robot3d::ModelJoint& j : r3d.joints) {
    if (!j.actuated()) continue;
    tinyxml2::XMLElement* servo = actuators->InsertNewChildElement("position");
    servo->SetAttribute("joint", j.name.c_str());
    servo->SetAttribute("kp", 10.0);
    servo->SetAttribute("forcelimited", "true");
    servo->SetAttribute("forcerange",
                        (std::to_string(-j.effort) + " " + std::to_string(j.effort)).c_str());
  }
  doc.SaveFile(mjcf.c_str());
  out.model = mj_loadXML(mjcf.c_str(), nullptr, error, sizeof(error));
  if (out.model == nullptr) throw std::runtime_error(std::string("MuJoCo MJCF: ") + error);
}

Result RunMujoco(const mjModel* model, const Settings& s) {
  mjModel* m = mj_copyModel(nullptr, model);
  m->opt.timestep = s.dt;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const double x0 = d->subtree_com[3 * 1 + 0];  // the free root's subtree: the whole organism
  const auto steps = static_cast<long>(std::llround(s.duration / s.dt));
  const double start = ThreadSeconds();
  for (long k = 0; k < steps; ++k) {
    for (int a = 0; a < m->nu; ++a) {
      d->ctrl[a] = robot3d::TravellingSine(a, d->time, s.amplitude, s.frequency, s.phase_lag);
    }
    mj_step(m, d);
  }
  const double wall = ThreadSeconds() - start;
  Result r{static_cast<double>(steps) / wall, d->subtree_com[3 * 1 + 0] - x0};
  mj_deleteData(d);
  mj_deleteModel(m);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  const std::vector<std::string> files = robot3d::bench::ParseArguments(
      argc, argv, s, {"morphologies/caterpillar.urdf", "tests/robot3d/data/chain7.urdf"});
  std::printf("# %g s at dt %g s, best of %d alternating runs, robot3d QuickStep %d iterations\n",
              s.duration, s.dt, s.repeat, s.iterations);
  std::printf("%-36s %14s %14s %7s %10s %10s\n", "model", "robot3d st/s", "MuJoCo st/s", "ratio",
              "r3d dx m", "mj dx m");
  int status = 0;
  for (const std::string& file : files) {
    try {
      const robot3d::Model model = robot3d::LoadModel(file);
      MujocoModel mj;
      LoadMujoco(model, file, mj);
      const auto [best_r3d, best_mj] =
          robot3d::bench::BestOfAlternating(model, s, [&] { return RunMujoco(mj.model, s); });
      const double ratio = best_r3d.steps_per_second / best_mj.steps_per_second;
      std::printf("%-36s %14.0f %14.0f %7.2f %10.3f %10.3f\n", file.c_str(),
                  best_r3d.steps_per_second, best_mj.steps_per_second, ratio,
                  best_r3d.displacement_x, best_mj.displacement_x);
      if (ratio < s.min_ratio) {
        std::fprintf(stderr, "%s: robot3d at %.2fx MuJoCo, below the required %.2fx\n",
                     file.c_str(), ratio, s.min_ratio);
        if (status == 0) status = 1;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
      status = 2;
    }
  }
  return status;
}
