// mocapdb.Skeleton: names, parents, offsets and the BVH channel layout of each joint.
#include "python/skeleton_binding.h"

#include <pybind11/stl.h>

#include <string>
#include <vector>

namespace mocapdb::python {

std::vector<uint32_t> JointIndices(const Skeleton& skeleton, const py::object& joints) {
  std::vector<uint32_t> indices;
  if (joints.is_none()) {
    indices.resize(skeleton.joint_count());
    for (uint32_t j = 0; j < indices.size(); ++j) indices[j] = j;
    return indices;
  }
  if (py::isinstance<py::str>(joints)) throw py::type_error("joints: expected a list, not a str");
  for (py::handle item : joints) {
    if (py::isinstance<py::str>(item)) {
      std::string name = item.cast<std::string>();
      int32_t index = skeleton.FindJoint(name);
      if (index < 0) throw StatusError(Status::NotFound("no joint named '" + name + "'"));
      indices.push_back(static_cast<uint32_t>(index));
    } else {
      const std::optional<long long> index = IntegerArgument(item, "joints");
      if (!index || *index < 0 ||
          static_cast<unsigned long long>(*index) >= skeleton.joint_count()) {
        throw py::index_error("joint " + std::string(py::str(item)) + " out of range (" +
                              std::to_string(skeleton.joint_count()) + " joints)");
      }
      indices.push_back(static_cast<uint32_t>(*index));
    }
  }
  return indices;
}

void BindSkeleton(py::module_& m) {
  py::class_<PySkeleton>(m, "Skeleton",
                         "The bind pose of a motion: joints in BVH declaration order (a parent "
                         "always before its children), End Sites apart. Immutable.")
      .def_property_readonly(
          "joint_count", [](const PySkeleton& s) { return s.skeleton->joint_count(); },
          "Number of joints (End Sites not counted).")
      .def("__len__", [](const PySkeleton& s) { return s.skeleton->joint_count(); })
      .def_property_readonly(
          "names",
          [](const PySkeleton& s) {
            std::vector<std::string> names;
            for (const Joint& joint : s.skeleton->joints()) names.push_back(joint.name);
            return names;
          },
          "Joint names, in joint order.")
      .def_property_readonly(
          "parents",
          [](const PySkeleton& s) {
            py::array_t<int32_t> parents(static_cast<py::ssize_t>(s.skeleton->joint_count()));
            auto out = parents.mutable_unchecked<1>();
            for (size_t j = 0; j < s.skeleton->joint_count(); ++j) {
              out(j) = s.skeleton->joint(j).parent;
            }
            return parents;
          },
          "int32 array (joints,): the parent of each joint, -1 for a root.")
      .def_property_readonly(
          "offsets",
          [](const PySkeleton& s) {
            py::array_t<float> offsets(
                {static_cast<py::ssize_t>(s.skeleton->joint_count()), py::ssize_t{3}});
            auto out = offsets.mutable_unchecked<2>();
            for (size_t j = 0; j < s.skeleton->joint_count(); ++j) {
              const Vec3& offset = s.skeleton->joint(j).offset;
              out(j, 0) = offset.x;
              out(j, 1) = offset.y;
              out(j, 2) = offset.z;
            }
            return offsets;
          },
          "float32 array (joints, 3): each joint's OFFSET in its parent's frame.")
      .def_property_readonly(
          "channels",
          [](const PySkeleton& s) {
            std::vector<std::vector<std::string>> channels;
            for (const Joint& joint : s.skeleton->joints()) {
              auto& names = channels.emplace_back();
              for (Channel c : joint.channels) names.emplace_back(ChannelName(c));
            }
            return channels;
          },
          "Each joint's BVH CHANNELS in file order, e.g. ['Zrotation', 'Yrotation', "
          "'Xrotation'].")
      .def_property_readonly(
          "translated_joints",
          [](const PySkeleton& s) {
            auto joints = s.skeleton->translated_joints();
            return std::vector<uint32_t>(joints.begin(), joints.end());
          },
          "The joints with position channels, in joint order.")
      .def_property_readonly(
          "end_sites",
          [](const PySkeleton& s) {
            py::list sites;
            for (const EndSite& site : s.skeleton->end_sites()) {
              sites.append(py::make_tuple(
                  site.parent, py::make_tuple(site.offset.x, site.offset.y, site.offset.z),
                  site.name));
            }
            return sites;
          },
          "End Sites as (parent joint, (x, y, z) offset, name).")
      .def(
          "index",
          [](const PySkeleton& s, const std::string& name) {
            int32_t index = s.skeleton->FindJoint(name);
            if (index < 0) throw StatusError(Status::NotFound("no joint named '" + name + "'"));
            return index;
          },
          py::arg("name"), "The index of the joint with this exact name (NotFoundError if none).")
      .def("__eq__",
           [](const PySkeleton& a, const PySkeleton& b) { return *a.skeleton == *b.skeleton; })
      .def("__repr__", [](const PySkeleton& s) {
        return "<mocapdb.Skeleton with " + std::to_string(s.skeleton->joint_count()) + " joints>";
      });
}

}  // namespace mocapdb::python
