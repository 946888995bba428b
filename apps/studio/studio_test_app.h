// The QApplication every studio test needs, created once (with the offscreen platform, so the
// tests need no display) before the first widget.
#ifndef GESIM_APPS_STUDIO_STUDIO_TEST_APP_H_
#define GESIM_APPS_STUDIO_STUDIO_TEST_APP_H_

#include <QString>
#include <QStringList>

namespace gesim::studio {

void EnsureApplication();

// A path inside a fresh temporary folder that lives until the test program ends.
QString TempPath(const QString& name);

// While it lives, no file of this process grows past `bytes` (RLIMIT_FSIZE, SIGXFSZ ignored): a
// write beyond fails with EFBIG, as on a full disk, after the first bytes went to the file.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(unsigned long long bytes);
  ~FileSizeLimit();
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  unsigned long long old_soft_;
  void (*old_handler_)(int);
};

// The names in `folder` (none of . and ..), sorted.
QStringList FolderEntries(const QString& folder);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_STUDIO_TEST_APP_H_
