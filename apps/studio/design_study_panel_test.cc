// The Design study panel: a slider-crank study run from the window gives the table
// run::DesignStudy gives when called directly, writes study.csv and study.json and shows the
// table and the plot; what the library refuses runs nothing and says why; Cancel writes no
// table.
#include "design_study_panel.h"

#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <chrono>
#include <string>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"
#include "gesim/output/study_table.h"
#include "gesim/run/study_testing.h"
#include "main_window.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

// Spins the event loop until the study ends (true) or `timeout_ms` (false).
bool WaitForFinished(DesignStudyPanel* panel, int timeout_ms) {
  if (!panel->running()) return true;
  QEventLoop loop;
  bool finished = false;
  QObject::connect(panel, &DesignStudyPanel::Finished, &loop, [&] {
    finished = true;
    loop.quit();
  });
  QTimer::singleShot(timeout_ms, &loop, &QEventLoop::quit);
  loop.exec();
  return finished;
}

QByteArray FileBytes(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

TEST(DesignStudyPanel, ASliderCrankStudyEqualsDesignStudyCalledDirectly) {
  EnsureApplication();
  // The window studies its document, saved beside the folder the table goes to.
  MainWindow window;
  const QString model_path = TempPath("design-study/centred.yaml");
  ASSERT_TRUE(QDir().mkpath(QFileInfo(model_path).path()));
  window.set_save_path_question([] { return QString(); });
  window.document()->Reset(model::ReadModelText(run::fixture::kCentredSliderCrank).model, true);
  ASSERT_TRUE(window.SaveAs(model_path));
  DesignStudyPanel* panel = window.design_study();
  ASSERT_NE(panel, nullptr);
  panel->vary_field()->setPlainText("l=0.05:0.3:6\n\n");
  panel->threads_field()->setValue(panel->threads_field()->maximum());
  panel->folder_field()->setText("study-out");  // beside the model
  ASSERT_TRUE(panel->Start()) << panel->status().toStdString();
  EXPECT_TRUE(panel->running());
  EXPECT_FALSE(panel->run_button()->isEnabled());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  ASSERT_TRUE(panel->last_ok()) << panel->status().toStdString();
  EXPECT_EQ(panel->progress_bar()->value(), 6);
  EXPECT_EQ(panel->progress_bar()->maximum(), 6);

  // run::DesignStudy called directly on the same text, one thread, another folder.
  run::StudySpec spec;
  spec.variations = {run::ParseVariation("l=0.05:0.3:6")};
  const std::string file = model_path.toStdString();
  const run::DesignStudy direct =
      run::DesignStudy::Prepare(file, model::WriteModelText(window.document()->model()), spec);
  run::StudyOptions options;
  options.out_dir = TempPath("design-study/direct").toStdString();
  const run::StudyOutcome expected = run::RunStudy(direct, options);
  EXPECT_EQ(panel->TableCsv().toStdString(), output::FormatStudyCsv(expected.table));
  // The files: study.csv byte for byte the direct one's, beside the model.
  const QString folder = QFileInfo(model_path).path() + "/study-out";
  EXPECT_EQ(panel->csv_path(), folder + "/study.csv");
  EXPECT_EQ(FileBytes(panel->csv_path()), FileBytes(QString::fromStdString(expected.csv_path)));
  EXPECT_TRUE(QFileInfo::exists(panel->json_path()));
  EXPECT_TRUE(panel->status().contains(
      QStringLiteral("%1 assembled, %2 failed").arg(expected.assembled).arg(expected.failed)))
      << panel->status().toStdString();

  // The table shown: a row per variant, the quantity's values, each row's status.
  QTableWidget* table = panel->table_view();
  ASSERT_EQ(table->rowCount(), 6);
  EXPECT_EQ(table->horizontalHeaderItem(1)->text(), "l");
  for (int r = 0; r < 6; ++r) {
    const output::StudyRow& row = expected.table.rows[static_cast<std::size_t>(r)];
    EXPECT_DOUBLE_EQ(table->item(r, 1)->text().toDouble(), 0.05 + 0.05 * r);
    EXPECT_EQ(table->item(r, 2)->text(), row.assembled ? "assembled" : "failed");
  }
  // The plot: the first plottable column against l, at the plot's size.
  EXPECT_EQ(panel->column_chooser()->currentText(), "piston:min");
  EXPECT_EQ(panel->plot_image().size(), QSize(640, 400));
  panel->column_chooser()->setCurrentIndex(panel->column_chooser()->findText("max_residual"));
  EXPECT_FALSE(panel->plot_image().isNull());
  // Saved as PNG and SVG by the suffix, at the plot's size; an unwritable path leaves nothing.
  const QString png = TempPath("design-study/plot.png"), svg = TempPath("design-study/plot.svg");
  QString error;
  ASSERT_TRUE(panel->SavePlot(png, &error)) << error.toStdString();
  EXPECT_EQ(QImage(png).size(), QSize(640, 400));
  ASSERT_TRUE(panel->SavePlot(svg, &error)) << error.toStdString();
  EXPECT_TRUE(FileBytes(svg).contains("viewBox=\"0 0 640 400\""));
  const QString nowhere = TempPath("design-study/no-such-folder/plot.png");
  EXPECT_FALSE(panel->SavePlot(nowhere, &error));
  EXPECT_TRUE(error.contains("no-such-folder")) << error.toStdString();
  EXPECT_FALSE(QFileInfo::exists(nowhere));
}

TEST(DesignStudyPanel, WhatTheLibraryRefusesRunsNothingAndSaysWhy) {
  EnsureApplication();
  DesignStudyPanel panel;
  panel.folder_field()->setText(TempPath("design-study/refused"));
  const std::string file = "centred.yaml";
  const std::string text = run::fixture::kCentredSliderCrank;
  struct Case {
    const char* vary;
    const char* reason;
  };
  for (const Case& k : {
           Case{"", "at least one"},
           Case{"l=a:b:3", "vary, line 1: variation 'l=a:b:3'"},
           Case{"l=0.1:0.2:3\nl=0.1:0.2:0", "vary, line 2:"},
           Case{"nope=1:2:3", "nope"},
           Case{"l=0.1:0.3", "a grid needs a COUNT"},
       }) {
    panel.vary_field()->setPlainText(k.vary);
    EXPECT_FALSE(panel.Start(file, text)) << k.vary;
    EXPECT_FALSE(panel.running());
    EXPECT_TRUE(panel.status().contains(k.reason))
        << k.vary << ": " << panel.status().toStdString();
  }
  // An incoherent base model: its errors, and nothing ran.
  panel.vary_field()->setPlainText("l=0.1:0.3:3");
  std::string broken = text;
  broken.replace(broken.find("equations: [rod, slider]"), 24, "equations: [rod]");
  EXPECT_FALSE(panel.Start(file, broken));
  EXPECT_TRUE(panel.status().contains("incoherent")) << panel.status().toStdString();
  // A relative folder for a model never saved.
  panel.folder_field()->setText("relative");
  EXPECT_FALSE(panel.Start("", text));
  EXPECT_TRUE(panel.status().contains("save the model first")) << panel.status().toStdString();
  EXPECT_TRUE(panel.table().rows.empty());
  QString error;
  EXPECT_FALSE(panel.SavePlot(TempPath("design-study/none.png"), &error));
  EXPECT_TRUE(error.contains("run a study first")) << error.toStdString();
}

TEST(DesignStudyPanel, LimitsBackendAndKeptVariantsAreGesimSweepsOptions) {
  EnsureApplication();
  DesignStudyPanel panel;
  const QString folder = TempPath("design-study/limits");
  panel.folder_field()->setText(folder);
  panel.vary_field()->setPlainText("l=0.3:0.5:3");
  // The piston spans [l - r, l + r]: l = 0.3 leaves [0.25, 0.7] at once, the others stay in.
  panel.limits_field()->setPlainText("piston=0.25:0.7");
  panel.backend_field()->setText("dense-lapack");
  panel.keep_variants_box()->setChecked(true);
  const std::string text = run::fixture::kCentredSliderCrank;
  ASSERT_TRUE(panel.Start("centred.yaml", text)) << panel.status().toStdString();
  ASSERT_TRUE(WaitForFinished(&panel, 60000));
  ASSERT_TRUE(panel.last_ok()) << panel.status().toStdString();

  run::StudySpec spec;
  spec.variations = {run::ParseVariation("l=0.3:0.5:3")};
  spec.limits = {run::ParseOutputLimit("piston=0.25:0.7")};
  spec.backends = {"dense-lapack"};
  run::StudyOptions options;
  options.out_dir = TempPath("design-study/limits-direct").toStdString();
  const run::StudyOutcome expected =
      run::RunStudy(run::DesignStudy::Prepare("centred.yaml", text, spec), options);
  EXPECT_EQ(panel.TableCsv().toStdString(), output::FormatStudyCsv(expected.table));
  ASSERT_EQ(panel.table().rows.size(), 3u);
  EXPECT_FALSE(panel.table().rows[0].assembled);
  EXPECT_EQ(panel.table().rows[0].kind, "limit");
  EXPECT_TRUE(panel.table().rows[2].assembled);
  // --trajectories: each variant's folder stays under FOLDER/variants.
  EXPECT_TRUE(QFileInfo::exists(folder + "/variants/2/trajectory.csv"));

  // What the library refuses: a limit that does not read, an output the model lacks, a backend
  // it does not know.
  struct Case {
    const char* limits;
    const char* backend;
    const char* reason;
  };
  for (const Case& k :
       {Case{"piston=0.7:0.2", "", "limits, line 1: limit 'piston=0.7:0.2'"},
        Case{"\nnowhere=0:1", "", "nowhere"}, Case{"", "no-such-backend", "no-such-backend"}}) {
    panel.limits_field()->setPlainText(k.limits);
    panel.backend_field()->setText(k.backend);
    EXPECT_FALSE(panel.Start("centred.yaml", text)) << k.reason;
    EXPECT_TRUE(panel.status().contains(k.reason)) << panel.status().toStdString();
  }
}

TEST(DesignStudyPanel, CancelEndsTheStudyWithinASecondAndWritesNoTable) {
  EnsureApplication();
  DesignStudyPanel panel;
  const QString folder = TempPath("design-study/cancelled");
  panel.folder_field()->setText(folder);
  panel.design_chooser()->setCurrentIndex(panel.design_chooser()->findData("lhs"));
  EXPECT_TRUE(panel.samples_field()->isEnabled());
  panel.samples_field()->setValue(40);
  panel.vary_field()->setPlainText("tIncr=0.00001:0.00002");
  ASSERT_TRUE(panel.Start("centred.yaml", run::fixture::kCentredSliderCrank))
      << panel.status().toStdString();
  QEventLoop wait;
  QTimer::singleShot(100, &wait, &QEventLoop::quit);
  wait.exec();
  const auto asked = std::chrono::steady_clock::now();
  panel.Cancel();
  ASSERT_TRUE(WaitForFinished(&panel, 10000));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count(), 1.0);
  EXPECT_TRUE(panel.last_cancelled());
  EXPECT_FALSE(QFileInfo::exists(folder + "/study.csv"));
  EXPECT_TRUE(panel.status().contains("cancelled")) << panel.status().toStdString();
  EXPECT_TRUE(panel.run_button()->isEnabled());
}

}  // namespace
}  // namespace gesim::studio
