#include "dem/contact_store.h"

#include <istream>
#include <ostream>
#include <stdexcept>

namespace grainflow::dem {

void ContactStore::remap(const std::vector<std::uint64_t>& old_keys, const std::vector<std::uint64_t>& new_keys) {
  std::vector<std::uint8_t> new_active(new_keys.size(), 0);
  std::vector<ContactHistory> new_history(new_keys.size());
  std::size_t k = 0;
  for (std::size_t o = 0; o < old_keys.size(); ++o) {
    if (!active[o]) continue;
    while (k < new_keys.size() && new_keys[k] < old_keys[o]) ++k;
    // A live contact is closer than the list radius, so it is always in the new list.
    if (k == new_keys.size() || new_keys[k] != old_keys[o])
      throw std::logic_error("contact store: a live contact is missing from the rebuilt neighbour list");
    new_active[k] = 1;
    new_history[k] = history[o];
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
