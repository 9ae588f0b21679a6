// rocklab-gui [run-dir] [--screenshot FILE.png]: the desktop view of a RockLab run directory.

#include <cstdio>
#include <memory>
#include <string_view>

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>

#include <QVTKOpenGLNativeWidget.h>

#include "main_window.hpp"

namespace {

// --help and --version need no window: answering them without a QApplication lets them work
// where there is no display (a QApplication aborts without one).
bool only_asks_for_info(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version")
      return true;
  }
  return false;
}

} // namespace

int main(int argc, char** argv) {
  // Must precede QApplication: VTK needs an OpenGL 3.2 core context, Qt's default is older.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  std::unique_ptr<QCoreApplication> app;
  if (only_asks_for_info(argc, argv))
    app = std::make_unique<QCoreApplication>(argc, argv);
  else
    app = std::make_unique<QApplication>(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("rocklab-gui"));
#ifdef ROCKLAB_VERSION
  QCoreApplication::setApplicationVersion(QStringLiteral(ROCKLAB_VERSION));
#endif

  QCommandLineParser args;
  args.setApplicationDescription(QStringLiteral("Desktop view of a RockLab run directory."));
  args.addHelpOption();
  args.addVersionOption();
  args.addPositionalArgument(QStringLiteral("run-dir"),
                             QStringLiteral("Run directory written by `rocklab run --out`."),
                             QStringLiteral("[run-dir]"));
  const QCommandLineOption screenshot(
      QStringLiteral("screenshot"),
      QStringLiteral("Render the first snapshot (or --frame) of run-dir into FILE.png and exit."),
      QStringLiteral("FILE.png"));
  args.addOption(screenshot);
  const QCommandLineOption field(QStringLiteral("field"),
                                 QStringLiteral("Colour by: displacement (default), velocity, "
                                                "force or coordination."),
                                 QStringLiteral("name"), QStringLiteral("displacement"));
  args.addOption(field);
  const QCommandLineOption frame(QStringLiteral("frame"),
                                 QStringLiteral("Snapshot to show first: 0 (default) … N-1, or "
                                                "-1 for the last."),
                                 QStringLiteral("index"), QStringLiteral("0"));
  args.addOption(frame);
  args.process(*app);
  const QStringList positional = args.positionalArguments();
  if (positional.size() > 1) args.showHelp(2);
  const bool batch = args.isSet(screenshot);
  bool frame_ok = false;
  const int first_frame = args.value(frame).toInt(&frame_ok);
  if (!frame_ok) {
    fputs("rocklab-gui: --frame needs an integer\n", stderr);
    return 2;
  }
  if (batch && positional.isEmpty()) {
    fputs("rocklab-gui: --screenshot needs a run directory\n", stderr);
    return 2;
  }

  rocklab::gui::MainWindow window;
  window.set_batch(batch);
  if (!window.select_field(args.value(field).toStdString())) {
    fputs("rocklab-gui: --field must be displacement, velocity, force or coordination\n", stderr);
    return 2;
  }
  window.show();
  if (!batch) {
    if (!positional.isEmpty()) {
      // After show(): error dialogs then have the window as parent.
      const QString dir = positional.front();
      QTimer::singleShot(0, &window, [&window, dir, first_frame] {
        if (window.open_run(dir.toStdString())) window.select_frame(first_frame);
      });
    }
    return QApplication::exec();
  }

  // Headless check: let Qt create the GL context (first expose), then render, save and quit.
  int status = 1;
  QTimer::singleShot(0, &window, [&] {
    if (window.open_run(positional.front().toStdString())) {
      window.select_frame(first_frame);
      if (window.save_screenshot(args.value(screenshot).toStdString())) status = 0;
    }
    QApplication::exit(status);
  });
  QApplication::exec();
  return status;
}
