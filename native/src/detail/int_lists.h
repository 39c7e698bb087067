#pragma once
// Many short lists of ints in one array (compressed rows): list i is items[first[i] .. first[i + 1]).
// Built by counting, in two passes over (list, item) pairs: no allocation per list, where a vector per
// vertex or face cost a collapse sweep a fifth of its time.

#include <cstddef>
#include <vector>

namespace meshmorph::detail {

class IntLists {
 public:
  struct Range {
    const int* first;
    const int* last;
    const int* begin() const { return first; }
    const int* end() const { return last; }
    std::size_t size() const { return static_cast<std::size_t>(last - first); }
  };

  // each(emit) calls emit(list, item) for every pair, the same pairs in the same order both times it
  // is called; each list keeps its items in that order.
  template <typename Each>
  IntLists(std::size_t lists, const Each& each) : first_(lists + 1, 0) {
    each([this](std::size_t list, int) { ++first_[list + 1]; });
    for (std::size_t i = 0; i < lists; ++i) first_[i + 1] += first_[i];
    items_.resize(static_cast<std::size_t>(first_[lists]));
    std::vector<int> fill(first_.begin(), first_.end() - 1);
    each([&](std::size_t list, int item) { items_[static_cast<std::size_t>(fill[list]++)] = item; });
  }

  Range operator[](std::size_t i) const { return {items_.data() + first_[i], items_.data() + first_[i + 1]}; }
  // List i's items, to reorder in place.
  int* begin_of(std::size_t i) { return items_.data() + first_[i]; }
  int* end_of(std::size_t i) { return items_.data() + first_[i + 1]; }
  std::size_t size() const { return first_.size() - 1; }

 private:
  std::vector<int> first_;
  std::vector<int> items_;
};

}  // namespace meshmorph::detail
