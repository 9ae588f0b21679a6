#pragma once
// The main window: File menu, 3D view, field/time controls and the summary side panel.

#include <filesystem>
#include <string>

#include <QMainWindow>
#include <QTimer>

#include "run_directory.hpp"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSlider;

namespace rocklab::gui {

class ParticleView;

class MainWindow : public QMainWindow {
  Q_OBJECT

public:
  explicit MainWindow(QWidget* parent = nullptr);

  // Errors go to stderr instead of dialogs: nobody is there to click them (--screenshot).
  void set_batch(bool batch) { batch_ = batch; }
  // Returns false when nothing could be shown; the reason was reported.
  bool open_run(const std::filesystem::path& dir);
  // For scripted checks: the same as picking in the combo box / moving the slider.
  // Field by source array name (see kFields); false if unknown. Frame -1 is the last one.
  bool select_field(const std::string& source);
  void select_frame(int index);
  // Renders the current frame into a PNG. Returns false after reporting why it failed.
  bool save_screenshot(const std::string& file);

private slots:
  void choose_run();
  void show_snapshot(int index);
  void field_changed(int index);
  void toggle_play();
  void advance();

private:
  void build_ui();
  void fill_summary_panel();
  void stop_playing();
  void report(const QString& title, const QString& text, bool error);

  bool batch_ = false;
  RunDirectory run_;
  FieldRanges ranges_;
  int shown_ = -1; // index of the snapshot on screen

  ParticleView* view_ = nullptr;
  QComboBox* field_ = nullptr;
  QSlider* slider_ = nullptr;
  QPushButton* play_ = nullptr;
  QLabel* time_ = nullptr;
  QLabel* facts_ = nullptr;
  QPlainTextEdit* results_ = nullptr;
  QTimer timer_;
};

} // namespace rocklab::gui
