#include "scheduler/task.h"

namespace tessera::scheduler {

const char* toString(TaskKind kind) {
  switch (kind) {
    case TaskKind::Tile:
      return "tile";
    case TaskKind::Assembly:
      return "assembly";
    case TaskKind::Radiosity:
      return "radiosity";
  }
  return "unknown";
}

const char* toString(TaskState state) {
  switch (state) {
    case TaskState::Waiting:
      return "waiting";
    case TaskState::Ready:
      return "ready";
    case TaskState::Leased:
      return "leased";
    case TaskState::Done:
      return "done";
    case TaskState::Failed:
      return "failed";
    case TaskState::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

}  // namespace tessera::scheduler
