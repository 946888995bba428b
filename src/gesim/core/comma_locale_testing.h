// For tests: the process runs under de_DE.UTF-8 (a ',' decimal separator, as the studio does
// under a German user's locale, Qt having called setlocale(LC_ALL, "")) while the object lives,
// then under the locale it had. A missing locale is a failure with the fix, never a silent pass.
#ifndef GESIM_CORE_COMMA_LOCALE_TESTING_H_
#define GESIM_CORE_COMMA_LOCALE_TESTING_H_

#include <clocale>
#include <string>

namespace gesim::testing {

class CommaDecimalLocale {
 public:
  CommaDecimalLocale() {
    const char* before = std::setlocale(LC_ALL, nullptr);
    before_ = before ? before : "C";
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8"}) {
      if (std::setlocale(LC_ALL, name) != nullptr) {
        ok_ = true;
        return;
      }
    }
  }
  ~CommaDecimalLocale() { std::setlocale(LC_ALL, before_.c_str()); }
  CommaDecimalLocale(const CommaDecimalLocale&) = delete;
  CommaDecimalLocale& operator=(const CommaDecimalLocale&) = delete;

  bool ok() const { return ok_; }
  std::string why() const {
    return "the de_DE.UTF-8 locale is not installed: run scripts/bootstrap (it generates it)";
  }

 private:
  std::string before_;
  bool ok_ = false;
};

}  // namespace gesim::testing

#endif  // GESIM_CORE_COMMA_LOCALE_TESTING_H_
