/**
 * @class   vtkHybridOutputWindow
 * @brief   a VTK output window that collects messages instead of printing them
 *
 * vtkHybridOutputWindow has one job: receive what VTK's error, warning and text macros display,
 * keep every error as one clean line (for a program's own error message) and the whole text (for
 * a log), and print nothing unless asked to. The hybridvr program, the benchmark and the
 * stability driver use it the same way:
 *
 * @code{.cpp}
 * vtkNew<vtkHybridOutputWindow> messages;
 * messages->SetVerbose(verbose); // also echo everything on stderr
 * messages->Install();           // VTK's messages come here from now on
 * ...
 * if (messages->GetNumberOfErrors() > 0)
 * {
 *   std::cerr << "rendering failed: " << messages->GetError(0) << "\n";
 * }
 * messages->Uninstall();
 * @endcode
 *
 * An error's line is CleanVTKMessage() of what VTK displays ("ERROR: In file, line N" dropped,
 * then "vtkClass (0x...): " dropped). Messages may arrive from several threads: they are
 * appended under a lock; read them when the work that produces them is done.
 *
 * @sa vtkOutputWindow vtkStringOutputWindow
 */

#ifndef vtkHybridOutputWindow_h
#define vtkHybridOutputWindow_h

#include "hybridvrRenderingSceneModule.h" // For export macro
#include "vtkOutputWindow.h"

#include <mutex>  // For the lock
#include <string> // For ivars
#include <vector> // For ivars

class HYBRIDVRRENDERINGSCENE_EXPORT vtkHybridOutputWindow : public vtkOutputWindow
{
public:
  static vtkHybridOutputWindow* New();
  vtkTypeMacro(vtkHybridOutputWindow, vtkOutputWindow);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Every message ends here (vtkOutputWindow routes errors, warnings and debug text through
   * DisplayText): appended to GetText(), and printed on stderr when Verbose.
   */
  void DisplayText(const char* text) override;

  /**
   * An error: its clean line is added to the errors, then it is displayed as any message.
   */
  void DisplayErrorText(const char* text) override;

  ///@{
  /**
   * Also print every message on stderr as it arrives. Default: false.
   */
  vtkSetMacro(Verbose, bool);
  vtkGetMacro(Verbose, bool);
  vtkBooleanMacro(Verbose, bool);
  ///@}

  /**
   * Make this the output window of VTK (vtkOutputWindow::SetInstance). Unless Verbose, also turn
   * vtkLogger's stderr output off: VTK's error macros log there besides the output window.
   */
  void Install();

  /**
   * Give VTK its default output window back, if this one is installed.
   */
  void Uninstall();

  ///@{
  /**
   * The errors displayed so far (since the last ClearErrors()), each as one clean line; GetError
   * returns "" for an index out of range, GetFirstError "" when there is none.
   */
  int GetNumberOfErrors();
  const char* GetError(int index);
  const char* GetFirstError() { return this->GetError(0); }
  void ClearErrors();
  ///@}

  ///@{
  /**
   * Everything displayed so far (since the last ClearText()), as VTK formatted it, one message
   * per line (as vtkStringOutputWindow::GetOutput()).
   */
  const char* GetText();
  void ClearText();
  ///@}

  /**
   * `text` as one line: line breaks and tabs become blanks, runs of blanks collapse, the ends
   * are trimmed (every error message of the scene layer and of the hybridvr program goes
   * through it).
   */
  static std::string OneLine(std::string text);

  /**
   * The message of a VTK error or warning event as one line: the "ERROR: In file, line N" /
   * "Warning: In ..." header and the "vtkClass (0x...): " prefix dropped; "" when nothing is
   * left.
   */
  static std::string CleanVTKMessage(const std::string& raw);

protected:
  vtkHybridOutputWindow();
  ~vtkHybridOutputWindow() override;

  bool Verbose;
  std::vector<std::string> Errors;
  std::string Text;
  std::mutex Lock;

private:
  vtkHybridOutputWindow(const vtkHybridOutputWindow&) = delete;
  void operator=(const vtkHybridOutputWindow&) = delete;
};

#endif
