#pragma once
// FlatHashMap<V>: open-addressing hash map from uint64_t keys to V (private to the map module).
//
// Linear probing over a power-of-two table kept at most half full, backward-shift deletion (no
// tombstones), keys mixed with the splitmix64 finaliser. The key kEmptyKey marks free slots;
// an entry with that key is kept in a separate side slot, so the full uint64_t range is usable.
// Iteration order is never exposed (callers keep their own deterministic order).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace vantage::internal {

template <typename V>
class FlatHashMap {
 public:
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

  FlatHashMap() { Rehash(kMinCapacity); }

  std::size_t size() const { return size_ + (side_.has_value() ? 1 : 0); }

  V* Find(std::uint64_t key) {
    if (key == kEmptyKey) return side_.has_value() ? &*side_ : nullptr;
    for (std::size_t i = Home(key);; i = (i + 1) & mask_) {
      if (slots_[i].key == key) return &slots_[i].value;
      if (slots_[i].key == kEmptyKey) return nullptr;
    }
  }
  const V* Find(std::uint64_t key) const { return const_cast<FlatHashMap*>(this)->Find(key); }

  // Inserts (key, value) if key is absent; returns the stored value and whether it inserted.
  std::pair<V*, bool> Insert(std::uint64_t key, V value) {
    if (key == kEmptyKey) {
      if (side_.has_value()) return {&*side_, false};
      side_.emplace(std::move(value));
      return {&*side_, true};
    }
    if (V* existing = Find(key)) return {existing, false};
    if (2 * (size_ + 1) > slots_.size()) Rehash(2 * slots_.size());
    std::size_t i = Home(key);
    while (slots_[i].key != kEmptyKey) i = (i + 1) & mask_;
    slots_[i].key = key;
    slots_[i].value = std::move(value);
    ++size_;
    return {&slots_[i].value, true};
  }

  bool Erase(std::uint64_t key) {
    if (key == kEmptyKey) {
      const bool had = side_.has_value();
      side_.reset();
      return had;
    }
    std::size_t i = Home(key);
    while (slots_[i].key != key) {
      if (slots_[i].key == kEmptyKey) return false;
      i = (i + 1) & mask_;
    }
    // Backward-shift: move later entries of the probe run into the hole when allowed.
    std::size_t hole = i;
    for (std::size_t j = (i + 1) & mask_; slots_[j].key != kEmptyKey; j = (j + 1) & mask_) {
      const std::size_t home = Home(slots_[j].key);
      // Entry j may fill the hole iff its home is not cyclically in (hole, j].
      const bool home_in_range =
          hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!home_in_range) {
        slots_[hole].key = slots_[j].key;
        slots_[hole].value = std::move(slots_[j].value);
        hole = j;
      }
    }
    slots_[hole].key = kEmptyKey;
    slots_[hole].value = V{};
    --size_;
    return true;
  }

  void Clear() {
    side_.reset();
    size_ = 0;
    slots_.assign(kMinCapacity, SlotEntry{});
    mask_ = kMinCapacity - 1;
  }

  void Reserve(std::size_t n) {
    std::size_t capacity = kMinCapacity;
    while (capacity < 2 * n) capacity *= 2;
    if (capacity > slots_.size()) Rehash(capacity);
  }

 private:
  static constexpr std::size_t kMinCapacity = 16;

  static std::uint64_t Mix(std::uint64_t x) {
    // splitmix64 finaliser (Steele, Lea, Flood 2014): full avalanche of the packed key.
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
  }
  std::size_t Home(std::uint64_t key) const { return static_cast<std::size_t>(Mix(key)) & mask_; }

  void Rehash(std::size_t capacity) {
    std::vector<SlotEntry> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    for (SlotEntry& entry : old) {
      if (entry.key == kEmptyKey) continue;
      std::size_t i = Home(entry.key);
      while (slots_[i].key != kEmptyKey) i = (i + 1) & mask_;
      slots_[i].key = entry.key;
      slots_[i].value = std::move(entry.value);
    }
  }

  struct SlotEntry {  // key and value side by side: one cache line per probe
    std::uint64_t key = kEmptyKey;
    V value{};
  };
  std::vector<SlotEntry> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;  // entries in the table (side slot not included)
  std::optional<V> side_;
};

}  // namespace vantage::internal
