// Umbrella header of iapf::sim: scenario, graph, communication links, sensing noise, simulator,
// broadphase, proximity, metrics and thread pool, on top of iapf::core and iapf::fcl. Needs
// Eigen, FCL and threads.
#pragma once

#include "iapf/fcl/fcl.hpp"
#include "iapf/sim/box_grid.hpp"
#include "iapf/sim/broadphase.hpp"
#include "iapf/sim/communication.hpp"
#include "iapf/sim/counter_rng.hpp"
#include "iapf/sim/graph.hpp"
#include "iapf/sim/metrics.hpp"
#include "iapf/sim/proximity.hpp"
#include "iapf/sim/scenario.hpp"
#include "iapf/sim/sensing.hpp"
#include "iapf/sim/simulator.hpp"
#include "iapf/sim/spatial_grid.hpp"
#include "iapf/sim/swept.hpp"
#include "iapf/sim/thread_pool.hpp"
