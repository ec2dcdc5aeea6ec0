#include "dem/contact/law.h"

namespace grainflow::dem::contact {

std::unique_ptr<ContactLaw> make_law(const ParameterValues& contact) {
  return LawRegistry::instance().create(contact.text("Law"), contact);
}

}  // namespace grainflow::dem::contact
