#pragma once
// Silences OpenMesh's own stderr chatter for a scope: the library reports problems through its
// exceptions, and an animator's Blender console should not fill with reader warnings.

#include <OpenMesh/Core/System/omstream.hh>

namespace meshmorph::detail {

class QuietOpenMesh {
 public:
  QuietOpenMesh() {
    omerr().disable();
    omlog().disable();
  }
  ~QuietOpenMesh() {
    omerr().enable();
    omlog().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;
};

}  // namespace meshmorph::detail
