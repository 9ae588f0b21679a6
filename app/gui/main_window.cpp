#include "main_window.hpp"

#include <algorithm>
#include <iostream>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QFileDialog>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QVBoxLayout>

#include <vtkUnstructuredGrid.h>

#include "particle_view.hpp"

namespace rocklab::gui {
namespace {

constexpr int kPlayIntervalMs = 200; // 5 frames/s: slow enough to read the time label

QString html_escape(const std::string& s) {
  return QString::fromStdString(s).toHtmlEscaped();
}

// A summary value as a person reads it: strings without quotes, numbers to 6 digits.
QString format_value(const nlohmann::json& v, const char* unit = "") {
  QString text;
  if (v.is_string())
    text = QString::fromStdString(v.get<std::string>());
  else if (v.is_number_float())
    text = QString::number(v.get<double>(), 'g', 6);
  else if (v.is_null())
    return QStringLiteral("–");
  else
    text = QString::fromStdString(v.dump());
  if (*unit) text += QStringLiteral(" ") + unit;
  return text.toHtmlEscaped();
}

QString time_text(double t) {
  return QStringLiteral("t = %1 s").arg(t, 0, 'g', 6);
}

} // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  build_ui();
  timer_.setInterval(kPlayIntervalMs);
  connect(&timer_, &QTimer::timeout, this, &MainWindow::advance);
}

void MainWindow::build_ui() {
  setWindowTitle(QStringLiteral("RockLab"));
  resize(1200, 760);

  QMenu* file = menuBar()->addMenu(QStringLiteral("&File"));
  QAction* open = file->addAction(QStringLiteral("&Open run directory…"));
  open->setShortcut(QKeySequence::Open);
  connect(open, &QAction::triggered, this, &MainWindow::choose_run);
  file->addSeparator();
  QAction* quit = file->addAction(QStringLiteral("&Quit"));
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  // Left: the view with its controls underneath. Right: the summary.
  auto* left = new QWidget;
  auto* left_layout = new QVBoxLayout(left);
  left_layout->setContentsMargins(0, 0, 0, 0);
  view_ = new ParticleView;
  left_layout->addWidget(view_, 1);

  auto* controls = new QHBoxLayout;
  controls->setContentsMargins(6, 0, 6, 6);
  controls->addWidget(new QLabel(QStringLiteral("Colour by:")));
  field_ = new QComboBox;
  for (const Field& f : kFields)
    field_->addItem(QStringLiteral("%1 (%2)").arg(f.label, f.unit));
  controls->addWidget(field_);
  play_ = new QPushButton(QStringLiteral("Play"));
  play_->setCheckable(true);
  controls->addWidget(play_);
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setRange(0, 0);
  controls->addWidget(slider_, 1);
  time_ = new QLabel(QStringLiteral("no run"));
  time_->setMinimumWidth(150);
  controls->addWidget(time_);
  left_layout->addLayout(controls);

  auto* panel = new QWidget;
  auto* panel_layout = new QVBoxLayout(panel);
  facts_ = new QLabel(QStringLiteral("Open a run directory (File > Open)."));
  facts_->setTextFormat(Qt::RichText);
  facts_->setWordWrap(true);
  facts_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  panel_layout->addWidget(facts_);
  panel_layout->addWidget(new QLabel(QStringLiteral("<b>Results</b>")));
  results_ = new QPlainTextEdit;
  results_->setReadOnly(true);
  results_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  results_->setLineWrapMode(QPlainTextEdit::NoWrap);
  panel_layout->addWidget(results_, 1);

  auto* split = new QSplitter;
  split->addWidget(left);
  split->addWidget(panel);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  split->setSizes({850, 350});
  setCentralWidget(split);

  connect(slider_, &QSlider::valueChanged, this, &MainWindow::show_snapshot);
  connect(field_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &MainWindow::field_changed);
  connect(play_, &QPushButton::clicked, this, &MainWindow::toggle_play);
  slider_->setEnabled(false);
  play_->setEnabled(false);
}

void MainWindow::report(const QString& title, const QString& text, bool error) {
  if (batch_) {
    std::cerr << "rocklab-gui: " << (error ? "error: " : "warning: ") << text.toStdString() << '\n';
  } else if (error) {
    QMessageBox::critical(this, title, text);
  } else {
    QMessageBox::warning(this, title, text);
  }
}

void MainWindow::choose_run() {
  const QString start = run_.dir.empty() ? QString() : QString::fromStdString(run_.dir.string());
  const QString dir = QFileDialog::getExistingDirectory(this, QStringLiteral("Open run directory"),
                                                        start, QFileDialog::ShowDirsOnly);
  if (!dir.isEmpty()) open_run(dir.toStdString());
}

bool MainWindow::open_run(const std::filesystem::path& dir) {
  stop_playing();
  RunDirectory run;
  FieldRanges ranges;
  {
    // Computing the series' colour range reads every snapshot once: can take a moment.
    QApplication::setOverrideCursor(Qt::WaitCursor);
    try {
      run = open_run_directory(dir);
      ranges = field_ranges(run.snapshots);
    } catch (const LoadError& e) {
      QApplication::restoreOverrideCursor();
      report(QStringLiteral("Cannot open run"), QString::fromStdString(e.what()), true);
      return false;
    }
    QApplication::restoreOverrideCursor();
  }
  run_ = std::move(run);
  ranges_ = ranges;
  for (const std::string& w : run_.warnings)
    report(QStringLiteral("Incomplete run directory"), QString::fromStdString(w), false);

  setWindowTitle(QStringLiteral("RockLab – %1").arg(QString::fromStdString(run_.dir.string())));
  fill_summary_panel();

  shown_ = -1;
  view_->reset_camera_on_next_snapshot();
  view_->set_snapshot(nullptr);
  field_changed(field_->currentIndex());
  const int n = static_cast<int>(run_.snapshots.size());
  const QSignalBlocker block(slider_); // show_snapshot is called once, below
  slider_->setRange(0, std::max(0, n - 1));
  slider_->setValue(0);
  slider_->setEnabled(n > 1);
  play_->setEnabled(n > 1);
  if (n == 0) {
    time_->setText(QStringLiteral("no snapshots"));
    return !run_.summary.is_null();
  }
  show_snapshot(0);
  return shown_ == 0;
}

void MainWindow::fill_summary_panel() {
  const nlohmann::json& s = run_.summary;
  if (!s.is_object()) {
    facts_->setText(QStringLiteral("<b>%1</b><br>no summary.json")
                        .arg(html_escape(run_.dir.filename().string())));
    results_->clear();
    return;
  }
  auto get = [&](const char* key) { return s.contains(key) ? s[key] : nlohmann::json(); };
  const nlohmann::json scenario = get("scenario");
  QString html = QStringLiteral("<b>%1</b><table cellspacing='3'>")
                     .arg(scenario.is_object() && scenario.contains("title")
                              ? format_value(scenario["title"])
                              : html_escape(run_.dir.filename().string()));
  auto row = [&](const char* name, const nlohmann::json& v, const char* unit = "") {
    html += QStringLiteral("<tr><td>%1</td><td>%2</td></tr>").arg(name, format_value(v, unit));
  };
  const nlohmann::json status = get("status");
  const bool failed = status.is_string() && status.get<std::string>() != "completed";
  html += QStringLiteral("<tr><td>status</td><td style='color:%1'><b>%2</b></td></tr>")
              .arg(failed ? "#c0392b" : "#1e8449", format_value(status));
  if (s.contains("error")) row("error", s["error"]);
  row("particles", get("particles"));
  row("steps", get("steps"));
  row("time step", get("time_step"), "s");
  row("simulated time", get("time"), "s");
  row("wall time", get("wall_seconds"), "s");
  html +=
      QStringLiteral("<tr><td>snapshots</td><td>%1</td></tr></table>").arg(run_.snapshots.size());
  facts_->setText(html);
  results_->setPlainText(s.contains("results") ? QString::fromStdString(s["results"].dump(2))
                                               : QStringLiteral("(no \"results\" in summary)"));
}

void MainWindow::show_snapshot(int index) {
  if (index < 0 || index >= static_cast<int>(run_.snapshots.size()) || index == shown_) return;
  const Snapshot& snap = run_.snapshots[static_cast<std::size_t>(index)];
  try {
    view_->set_snapshot(read_snapshot(snap), snap.time);
  } catch (const LoadError& e) {
    // The file may have changed since the run was opened (a run still writing, say).
    stop_playing();
    report(QStringLiteral("Cannot read snapshot"), QString::fromStdString(e.what()), true);
    return;
  }
  shown_ = index;
  time_->setText(QStringLiteral("%1   (%2/%3)")
                     .arg(time_text(snap.time))
                     .arg(index + 1)
                     .arg(run_.snapshots.size()));
}

void MainWindow::field_changed(int index) {
  if (index < 0 || index >= static_cast<int>(kFields.size())) return;
  const auto i = static_cast<std::size_t>(index);
  view_->set_field(kFields[i], ranges_[i]);
}

void MainWindow::stop_playing() {
  timer_.stop();
  play_->setChecked(false);
  play_->setText(QStringLiteral("Play"));
}

void MainWindow::toggle_play() {
  if (timer_.isActive()) {
    stop_playing();
    return;
  }
  // Play from the end restarts: otherwise the button would seem to do nothing.
  if (slider_->value() == slider_->maximum()) slider_->setValue(0);
  play_->setChecked(true);
  play_->setText(QStringLiteral("Pause"));
  timer_.start();
}

void MainWindow::advance() {
  slider_->setValue(std::min(slider_->value() + 1, slider_->maximum()));
  // Stop on the last frame itself, not one tick later: the button then reads "Play" at once.
  if (slider_->value() >= slider_->maximum()) stop_playing();
}

bool MainWindow::select_field(const std::string& source) {
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    if (source == kFields[i].source) {
      field_->setCurrentIndex(static_cast<int>(i));
      return true;
    }
  }
  return false;
}

void MainWindow::select_frame(int index) {
  slider_->setValue(index < 0 ? slider_->maximum() : std::min(index, slider_->maximum()));
}

bool MainWindow::save_screenshot(const std::string& file) {
  const std::string err = view_->save_png(file);
  if (!err.empty()) {
    report(QStringLiteral("Screenshot"), QString::fromStdString(err), true);
    return false;
  }
  return true;
}

} // namespace rocklab::gui
