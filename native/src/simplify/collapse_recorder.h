#pragma once
// A binary Decimater module that allows every collapse and writes each one down as it happens, so
// that simplification can be undone by vertex splits. It adds no priority work to the heap updates.

#include <OpenMesh/Tools/Decimater/ModBaseT.hh>

#include <vector>

#include "meshmorph/simplify/simplify.h"

namespace meshmorph::detail {

template <typename MeshT>
class ModCollapseRecorderT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModCollapseRecorderT, MeshT, CollapseRecorder);

  explicit ModCollapseRecorderT(MeshT& mesh) : Base(mesh, true) {}

  void set_sink(std::vector<EdgeCollapse>* sink) { sink_ = sink; }

  float collapse_priority(const CollapseInfo&) override { return Base::LEGAL_COLLAPSE; }

  void preprocess_collapse(const CollapseInfo& ci) override {
    sink_->push_back({ci.v0.idx(), ci.v1.idx(), ci.vl.is_valid() ? ci.vl.idx() : -1,
                      ci.vr.is_valid() ? ci.vr.idx() : -1});
  }

 private:
  std::vector<EdgeCollapse>* sink_ = nullptr;
};

}  // namespace meshmorph::detail
