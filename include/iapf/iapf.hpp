// Umbrella header of iapf::core, the on-board part: types, fields, consensus, dynamics,
// closed-form obstacle geometry, the per-UAV controller and its validation. Needs Eigen only;
// builds with -fno-exceptions -fno-rtti; no I/O, no threads, nothing allocated in a control step.
// The FCL backend is iapf/fcl/fcl.hpp, the simulator iapf/sim/sim.hpp, everything iapf/all.hpp.
#pragma once

#include "iapf/box.hpp"
#include "iapf/consensus.hpp"
#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/fields/attractive.hpp"
#include "iapf/fields/classic_apf.hpp"
#include "iapf/fields/field_result.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"
#include "iapf/inbox.hpp"
#include "iapf/lanes.hpp"
#include "iapf/num_diff.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/types.hpp"
#include "iapf/validation.hpp"
#include "iapf/version.hpp"
