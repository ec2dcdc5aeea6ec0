#include "dem/contact_store.h"

#include <algorithm>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace grainflow::dem {

void ContactStore::remap(const std::vector<std::uint32_t>& old_first, const std::vector<std::uint32_t>& old_second,
                         const std::vector<std::uint32_t>& new_first, const std::vector<std::uint32_t>& new_second,
                         const std::vector<std::uint32_t>& new_slot, std::size_t n) {
  // Rows of the new list by first slot (the list is sorted by first, then second).
  row_.assign(n + 1, 0);
  for (auto i : new_first) ++row_[i + 1];
  for (std::size_t i = 0; i < n; ++i) row_[i + 1] += row_[i];
  std::vector<std::uint8_t> new_active(new_first.size(), 0);
  std::vector<ContactHistory> new_history(new_first.size());
  const bool moved = !new_slot.empty();
  for (std::size_t o = 0; o < old_first.size(); ++o) {
    if (!active[o]) continue;
    std::uint32_t a = old_first[o], b = old_second[o];
    if (moved) a = new_slot[a], b = new_slot[b];
    const bool flipped = a > b;
    if (flipped) std::swap(a, b);
    const auto lo = new_second.begin() + std::ptrdiff_t(row_[a]), hi = new_second.begin() + std::ptrdiff_t(row_[a + 1]);
    const auto it = std::lower_bound(lo, hi, b);
    // A live contact is closer than the list radius, so it is always in the new list.
    if (it == hi || *it != b)
      throw std::logic_error("Shear/Shear rate or Run/Time step too large: a pair in contact moved further than the "
                             "neighbour-list skin (Run/Skin) in one step, so its contact is lost at the list rebuild");
    const std::size_t k = std::size_t(it - new_second.begin());
    new_active[k] = 1;
    new_history[k] = history[o];
    // The tangential displacement is that of the first particle relative to the second.
    if (flipped)
      for (double& x : new_history[k].xi) x = -x;
  }
  active.swap(new_active);
  history.swap(new_history);
}

std::size_t ContactStore::live() const {
  std::size_t n = 0;
  for (auto a : active) n += a;
  return n;
}

void ContactStore::write(std::ostream& out) const {
  const std::uint64_t n = active.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(active.data()), std::streamsize(n));
  out.write(reinterpret_cast<const char*>(history.data()), std::streamsize(n * sizeof(ContactHistory)));
}

void ContactStore::read(std::istream& in) {
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  resize(n);
  in.read(reinterpret_cast<char*>(active.data()), std::streamsize(n));
  in.read(reinterpret_cast<char*>(history.data()), std::streamsize(n * sizeof(ContactHistory)));
}

}  // namespace grainflow::dem
