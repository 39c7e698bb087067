#pragma once
// A binary Decimater module that allows every collapse and writes each one down as it happens, so
// that simplification can be undone by vertex splits. It adds no priority work to the heap updates
// but a poll of the cancel check: the Decimater can spend long between collapses (rejected candidates
// on flat regions), where its observer is not called. Once cancelled it allows no collapse, so the
// Decimater drains its heap and returns.

#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <vector>

#include "detail/cancel_check.h"
#include "meshmorph/simplify/simplify.h"

namespace meshmorph::detail {

template <typename MeshT>
class ModCollapseRecorderT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModCollapseRecorderT, MeshT, CollapseRecorder);

  explicit ModCollapseRecorderT(MeshT& mesh) : Base(mesh, true) {}

  void set_sink(std::vector<EdgeCollapse>* sink) { sink_ = sink; }

  void set_cancel(const CancelCheck* cancel) { cancel_ = cancel; }
  bool stopped() const { return stopped_; }

  float collapse_priority(const CollapseInfo&) override {
    if (cancel_ && !stopped_) {
      try {
        (*cancel_)();
      } catch (const CancelledError&) {
        stopped_ = true;
      }
    }
    return stopped_ ? Base::ILLEGAL_COLLAPSE : Base::LEGAL_COLLAPSE;
  }

  void preprocess_collapse(const CollapseInfo& ci) override {
    sink_->push_back(
        {ci.v0.idx(), ci.v1.idx(), ci.vl.is_valid() ? ci.vl.idx() : -1, ci.vr.is_valid() ? ci.vr.idx() : -1});
  }

 private:
  std::vector<EdgeCollapse>* sink_ = nullptr;
  const CancelCheck* cancel_ = nullptr;
  bool stopped_ = false;
};

}  // namespace meshmorph::detail
