#include "studio_test_app.h"

#include <sys/resource.h>

#include <QApplication>
#include <QDir>
#include <QTemporaryDir>
#include <csignal>

namespace gesim::studio {

void EnsureApplication() {
  if (QApplication::instance() != nullptr) return;
  qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "studio_test";
  static char* argv[] = {name, nullptr};
  // Never destroyed: a static QApplication would be destroyed after Qt's own statics, and its
  // input devices (made by the first mouse event or shown window) crash unregistering from
  // them at exit. The pointer keeps it reachable, so leak checkers do not count it.
  static QApplication* app = new QApplication(argc, argv);
  (void)app;
}

QString TempPath(const QString& name) {
  static QTemporaryDir dir;
  return dir.filePath(name);
}

FileSizeLimit::FileSizeLimit(unsigned long long bytes) {
  old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit{};
  ::getrlimit(RLIMIT_FSIZE, &limit);
  old_soft_ = limit.rlim_cur;
  limit.rlim_cur = static_cast<rlim_t>(bytes);
  ::setrlimit(RLIMIT_FSIZE, &limit);
}

FileSizeLimit::~FileSizeLimit() {
  rlimit limit{};
  ::getrlimit(RLIMIT_FSIZE, &limit);
  limit.rlim_cur = static_cast<rlim_t>(old_soft_);
  ::setrlimit(RLIMIT_FSIZE, &limit);
  std::signal(SIGXFSZ, old_handler_);
}

QStringList FolderEntries(const QString& folder) {
  return QDir(folder).entryList(
      QDir::AllEntries | QDir::Hidden | QDir::System | QDir::NoDotAndDotDot, QDir::Name);
}

}  // namespace gesim::studio
