#include "ode_world.h"

#include <mutex>

namespace selp::sim::internal {
namespace {

std::mutex& InitMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

void EnsureOdeThread() {
  // dInitODE2 must run once before any other ODE call; per-thread data must
  // be allocated in every thread using ODE. This ODE build keeps that data
  // in process globals (no TLS), so allocation is serialised. dCloseODE is
  // never called: other threads may still simulate at process exit.
  thread_local bool ready = false;
  if (ready) return;
  std::lock_guard<std::mutex> lock(InitMutex());
  static const bool initialised = dInitODE2(0) != 0;
  (void)initialised;
  dAllocateODEDataForThread(dAllocateMaskAll);
  ready = true;
}

OdeWorld::OdeWorld() {
  EnsureOdeThread();
  threading = dThreadingAllocateSelfThreadedImplementation();
  world = dWorldCreate();
  dWorldSetStepThreadingImplementation(
      world, dThreadingImplementationGetFunctions(threading), threading);
  space = dSimpleSpaceCreate(nullptr);
  contacts = dJointGroupCreate(0);
}

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(contacts);
  dSpaceDestroy(space);  // destroys the geoms it holds (cleanup mode on)
  dWorldDestroy(world);  // destroys its bodies and joints
  dThreadingFreeImplementation(threading);
}

}  // namespace selp::sim::internal
