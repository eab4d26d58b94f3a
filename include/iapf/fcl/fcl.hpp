// Umbrella header of iapf::fcl: the core (iapf/iapf.hpp) and its FCL distance backend.
#pragma once

#include "iapf/fcl/distance.hpp"
#include "iapf/iapf.hpp"
