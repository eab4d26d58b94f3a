// Everything: iapf::core, iapf::fcl and iapf::sim (the iapf::iapf target).
#pragma once

#include "iapf/fcl/fcl.hpp"
#include "iapf/iapf.hpp"
#include "iapf/sim/sim.hpp"
