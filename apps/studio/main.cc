// gesim-studio [FILE] [--screenshot FILE.png]: the desktop application (docs/studio.md).
// With --screenshot it opens FILE, renders the main window (1280 x 800, the mechanism view
// included) to the PNG and exits, which works without a display under QT_QPA_PLATFORM=offscreen.
#include <QApplication>
#include <QCommandLineParser>
#include <cstdio>

#include "main_window.h"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("gesim-studio");
  QApplication::setApplicationVersion("0.1.0");

  QCommandLineParser parser;
  parser.setApplicationDescription(
      "gesim-studio: edit, check and (soon) run gesim models (Group Equations kinematics).");
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption screenshot(
      "screenshot", "Render the main window to FILE.png and exit (QT_QPA_PLATFORM=offscreen).",
      "FILE.png");
  parser.addOption(screenshot);
  parser.addPositionalArgument("FILE", "The model file to open.", "[FILE]");
  parser.process(app);
  const QStringList files = parser.positionalArguments();
  if (files.size() > 1) {
    std::fprintf(stderr, "gesim-studio: one model file at most (got %lld)\n",
                 static_cast<long long>(files.size()));
    return 2;
  }

  gesim::studio::MainWindow window;
  if (!files.isEmpty() && !window.OpenFile(files.front())) {
    std::fprintf(stderr, "gesim-studio: %s: cannot open\n", qPrintable(files.front()));
    if (parser.isSet(screenshot)) return 1;
  }
  window.show();
  if (parser.isSet(screenshot)) {
    QApplication::processEvents();
    const QString out = parser.value(screenshot);
    if (!window.SaveScreenshot(out)) {
      std::fprintf(stderr, "gesim-studio: %s: cannot write the screenshot\n", qPrintable(out));
      return 1;
    }
    return 0;
  }
  return QApplication::exec();
}
