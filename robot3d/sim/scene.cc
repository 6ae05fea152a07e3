#include "robot3d/sim/scene.h"

namespace robot3d {

void ListGeoms(const State& state, GeomSet set, std::vector<SceneGeom>& out) {
  out.clear();
  for (int r = 0; r < state.robots(); ++r) {
    const Model& model = state.model(RobotId{r});
    auto add = [&](const ModelGeom& g, const Eigen::Isometry3d& pose) {
      SceneGeom s;
      s.type = g.shape.type;
      s.size = g.shape.size;
      s.mesh = g.shape.mesh.get();
      s.pose = pose;
      s.robot = r;
      s.link = g.link;
      s.module = g.module;
      s.module_type = g.module >= 0 ? &model.modules[g.module].type : nullptr;
      out.push_back(s);
    };
    if (set == GeomSet::kCollision) {
      for (std::size_t g = 0; g < model.collisions.size(); ++g) {
        add(model.collisions[g],
            state.kinematics().CollisionGeomPose(RobotId{r}, GeomId{static_cast<int>(g)}));
      }
      continue;
    }
    std::vector<unsigned char> has_visual(model.links.size(), 0);
    for (std::size_t g = 0; g < model.visuals.size(); ++g) {
      has_visual[model.visuals[g].link] = 1;
      add(model.visuals[g],
          state.kinematics().VisualGeomPose(RobotId{r}, GeomId{static_cast<int>(g)}));
    }
    for (std::size_t g = 0; g < model.collisions.size(); ++g) {
      if (!has_visual[model.collisions[g].link]) {
        add(model.collisions[g],
            state.kinematics().CollisionGeomPose(RobotId{r}, GeomId{static_cast<int>(g)}));
      }
    }
  }
}

std::vector<SceneGeom> ListGeoms(const State& state, GeomSet set) {
  std::vector<SceneGeom> out;
  ListGeoms(state, set, out);
  return out;
}

}  // namespace robot3d
