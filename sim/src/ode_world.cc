#include "ode_world.h"

#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <string>

#include "selp/common/log.h"

namespace selp::sim::internal {
namespace {

std::mutex& InitMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string Format(const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  return text;
}

// ODE prints its messages (e.g. "LCP internal error, s <= 0") to stderr,
// which would break selpd's JSON log: they go through the log instead.
void OnOdeMessage(int code, const char* format, va_list args) {
  log()->warn("ODE message {}: {}", code, Format(format, args));
}
void OnOdeDebug(int code, const char* format, va_list args) {
  log()->error("ODE internal error {}: {}", code, Format(format, args));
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
  static const bool initialised = [] {
    dSetMessageHandler(OnOdeMessage);
    // ODE aborts after its error and debug handlers return; they only make
    // the reason visible in the log.
    dSetErrorHandler(OnOdeDebug);
    dSetDebugHandler(OnOdeDebug);
    return dInitODE2(0) != 0;
  }();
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
