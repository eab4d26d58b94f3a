// Umbrella header: the whole iapf library (header-only; needs Eigen 3 and FCL).
#pragma once

#include "iapf/consensus.hpp"
#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/fields/attractive.hpp"
#include "iapf/fields/classic_apf.hpp"
#include "iapf/fields/field_result.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"
#include "iapf/graph.hpp"
#include "iapf/metrics.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/scenario.hpp"
#include "iapf/simulator.hpp"
#include "iapf/types.hpp"
#include "iapf/validation.hpp"
#include "iapf/version.hpp"
