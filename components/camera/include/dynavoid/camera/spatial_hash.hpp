// A reusable open-addressing hash map from integer 3-D grid cells to dense ids.
// Used by the voxel filter (cell = voxel) and the radius outlier filter (cell =
// search-grid cell). Capacity only grows; clear() resets only the slots used, so a
// frame loop does no allocation once the table has reached its working size.
#pragma once

#include <cstdint>
#include <vector>

namespace dynavoid::camera {

/// Integer cell coordinates are packed into 21 bits each (range [-2^20, 2^20)).
inline constexpr std::int64_t kCellCoordLimit = std::int64_t{1} << 20;

/// Packs (ix, iy, iz) into one key. Precondition: each in [-kCellCoordLimit, kCellCoordLimit).
inline std::uint64_t pack_cell(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return static_cast<std::uint64_t>(ix + kCellCoordLimit) |
         (static_cast<std::uint64_t>(iy + kCellCoordLimit) << 21) |
         (static_cast<std::uint64_t>(iz + kCellCoordLimit) << 42);
}

class CellHashMap {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  /// Makes room for at least n distinct keys at load factor <= 0.5 (allocates only
  /// when n exceeds every earlier request; call between frames). Clears the map.
  void reserve(std::size_t n) {
    std::size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    if (cap > slots_.size()) {
      allocate(cap);
    } else {
      clear();
    }
  }

  /// Doubles the capacity keeping every key and id (allocates: used only when a
  /// frame has more distinct keys than any before it).
  void grow() {
    std::vector<Slot> old;
    old.reserve(used_.size());
    for (std::uint32_t s : used_) old.push_back(slots_[s]);
    allocate(2 * slots_.size());
    bool inserted = false;
    for (const Slot& s : old) find_or_insert(s.key, s.val, &inserted);
  }

  /// Removes every key (cost proportional to the number of keys inserted).
  void clear() {
    for (std::uint32_t s : used_) slots_[s] = Slot{};
    used_.clear();
  }

  std::size_t size() const { return used_.size(); }
  std::size_t capacity_keys() const { return slots_.size() / 2; }

  /// Returns the id of key, inserting `next_id` when absent (then *inserted = true).
  /// Precondition: size() < capacity_keys() (or the key is present).
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t next_id, bool* inserted) {
    std::size_t s = slot_of(key);
    while (true) {
      Slot& sl = slots_[s];
      if (sl.key == key) {
        *inserted = false;
        return sl.val;
      }
      if (sl.key == kEmptyKey) {
        sl.key = key;
        sl.val = next_id;
        used_.push_back(static_cast<std::uint32_t>(s));
        *inserted = true;
        return next_id;
      }
      s = (s + 1) & mask_;
    }
  }

  /// The id of key, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    if (slots_.empty()) return kNone;
    std::size_t s = slot_of(key);
    while (true) {
      const Slot& sl = slots_[s];
      if (sl.key == key) return sl.val;
      if (sl.key == kEmptyKey) return kNone;
      s = (s + 1) & mask_;
    }
  }

 private:
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};  // never produced by pack_cell
  struct Slot {  // key and id side by side: one cache line access per probe
    std::uint64_t key = kEmptyKey;
    std::uint32_t val = kNone;
  };

  void allocate(std::size_t cap) {
    slots_.assign(cap, Slot{});
    used_.clear();
    used_.reserve(cap / 2);
    mask_ = cap - 1;
    shift_ = 64;
    for (std::size_t c = cap; c > 1; c >>= 1) --shift_;
  }
  // Four cells adjacent along x share one 64-byte line of slots (4 x 16 B): the
  // block (key >> 2) is hashed, the low two bits of x pick the slot inside it. Points
  // arrive in image order, so a new cell is usually next to the previous one and its
  // slot is already in cache.
  std::size_t slot_of(std::uint64_t key) const {
    const std::size_t block =
        static_cast<std::size_t>(((key >> 2) * 0x9E3779B97F4A7C15ull) >> (shift_ + 2));
    return ((block << 2) | static_cast<std::size_t>(key & 3)) & mask_;
  }

  std::vector<Slot> slots_;
  std::vector<std::uint32_t> used_;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

}  // namespace dynavoid::camera
