#include "studio_test_app.h"

#include <QApplication>
#include <QTemporaryDir>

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

}  // namespace gesim::studio
