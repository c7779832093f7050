# acme.linear_drag: an example force-element plugin, built and loaded as a joint plugin is
# (orthodyn_add_joint_plugin: one MODULE library, one exported entry point, which registers joint
# types, force-element types or both). A scene uses it with <plugin library=...> and
# <force type="acme.linear_drag">.
orthodyn_add_joint_plugin(acme_drag linear_drag.cc)
orthodyn_set_warnings(acme_drag)
