// Process- and thread-level ODE set-up (docs/simulation.md): dInitODE2 once per
// process, dAllocateODEDataForThread once in every thread that simulates.
// Plus an owning handle for one world, its collision space and contacts.
#pragma once

#include <ode/ode.h>

namespace selp::sim::internal {

/// Initialises ODE for the calling thread (and the process, once).
void EnsureOdeThread();

/// One simulation's ODE objects, destroyed together.
struct OdeWorld {
  OdeWorld();
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  // The world's own stepping job queue: ODE's default one is a single
  // process-wide object, so two worlds stepping in two threads corrupt it.
  dThreadingImplementationID threading{nullptr};
  dWorldID world{nullptr};
  dSpaceID space{nullptr};
  dJointGroupID contacts{nullptr};
};

}  // namespace selp::sim::internal
