#include "world/kinematics.h"

namespace lifeline::world {

void forward_kinematics(const HandModel& model, HandKinematics& data) {
  for (int i = 0; i < kDof; ++i) {
    const Body& b = model.body(i);
    data.parent_to_body[i] = joint_transform(b, data.q[i]) * b.placement;
    data.ccs_to_body[i] = b.parent == kTorso ? data.parent_to_body[i]
                                             : data.parent_to_body[i] * data.ccs_to_body[b.parent];
  }
}

JointVector point_jacobian_row(const HandModel& model, const HandKinematics& data, int body,
                               const Vec3& point, const Vec3& direction) {
  JointVector row = JointVector::Zero();
  for (int j = body; j != kTorso; j = model.parent(j)) {
    const Vec3 axis = body_rotation(data, j) * model.body(j).axis;
    row[j] = model.body(j).joint == JointType::revolute
                 ? direction.dot(axis.cross(point - body_origin(data, j)))
                 : direction.dot(axis);
  }
  return row;
}

Vec3 point_velocity(const HandModel& model, const HandKinematics& data, int body,
                    const Vec3& point) {
  Vec3 v = Vec3::Zero();
  for (int j = body; j != kTorso; j = model.parent(j)) {
    const Vec3 axis = body_rotation(data, j) * model.body(j).axis;
    v += data.qd[j] * (model.body(j).joint == JointType::revolute
                           ? Vec3(axis.cross(point - body_origin(data, j)))
                           : axis);
  }
  return v;
}

}  // namespace lifeline::world
