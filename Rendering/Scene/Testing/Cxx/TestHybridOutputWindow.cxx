// TestHybridOutputWindow: VTK's messages go to the installed vtkHybridOutputWindow: errors as
// clean lines, everything in the text, nothing on stderr unless Verbose; several threads at
// once; the string helpers.

#include "vtkHybridOutputWindow.h"
#include "hybridSceneTestCheck.h"

#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkOutputWindow.h"

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace
{
// std::cerr goes to a buffer while it lives.
class CerrCapture
{
public:
  CerrCapture()
    : Saved(std::cerr.rdbuf(this->Buffer.rdbuf()))
  {
  }
  ~CerrCapture() { std::cerr.rdbuf(this->Saved); }
  std::string Text() const { return this->Buffer.str(); }

private:
  std::ostringstream Buffer;
  std::streambuf* Saved;
};

void TestCollects()
{
  vtkNew<vtkHybridOutputWindow> messages;
  CHECK(!messages->GetVerbose());
  messages->Install();
  CHECK(vtkOutputWindow::GetInstance() == messages.Get());
  vtkNew<vtkObject> source;
  std::string printed;
  {
    CerrCapture capture;
    vtkErrorWithObjectMacro(source, "the first problem");
    vtkWarningWithObjectMacro(source, "a warning");
    vtkErrorWithObjectMacro(source, "the second\nproblem,   on two lines");
    vtkOutputWindow::GetInstance()->DisplayText("plain text");
    printed = capture.Text();
  }
  CHECK(printed.empty()); // not Verbose: nothing on stderr
  CHECK(messages->GetNumberOfErrors() == 2);
  CHECK(std::string(messages->GetError(0)) == "the first problem");
  CHECK(std::string(messages->GetFirstError()) == "the first problem");
  CHECK(std::string(messages->GetError(1)) == "the second");
  CHECK(std::string(messages->GetError(2)).empty() && std::string(messages->GetError(-1)).empty());
  const std::string text = messages->GetText();
  CHECK(text.find("ERROR: In ") != std::string::npos);
  CHECK(text.find("the first problem") != std::string::npos);
  CHECK(text.find("a warning") != std::string::npos);
  CHECK(text.find("plain text\n") != std::string::npos);
  messages->ClearErrors();
  CHECK(messages->GetNumberOfErrors() == 0 && std::string(messages->GetFirstError()).empty());
  CHECK(!std::string(messages->GetText()).empty());
  messages->ClearText();
  CHECK(std::string(messages->GetText()).empty());

  // Verbose: the messages are printed as they come, and collected too.
  messages->VerboseOn();
  {
    CerrCapture capture;
    vtkErrorWithObjectMacro(source, "loud problem");
    printed = capture.Text();
  }
  CHECK(printed.find("loud problem") != std::string::npos);
  CHECK(messages->GetNumberOfErrors() == 1);

  messages->Uninstall();
  CHECK(vtkOutputWindow::GetInstance() != messages.Get());
  messages->Uninstall(); // not installed: nothing happens
  CHECK(messages->GetReferenceCount() == 1);
}

// Errors from several threads at once all arrive, none torn.
void TestThreads()
{
  vtkNew<vtkHybridOutputWindow> messages;
  messages->Install();
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
  {
    threads.emplace_back([&messages, t]() {
      for (int i = 0; i < 100; ++i)
      {
        messages->DisplayErrorText(("ERROR: In x.cxx, line 1\nvtkObject (0x1): thread " +
          std::to_string(t) + "\n\n").c_str());
      }
    });
  }
  for (std::thread& thread : threads)
  {
    thread.join();
  }
  CHECK(messages->GetNumberOfErrors() == 400);
  for (int i = 0; i < messages->GetNumberOfErrors(); ++i)
  {
    CHECK(std::string(messages->GetError(i)).rfind("thread ", 0) == 0);
  }
  messages->Uninstall();
}

void TestStrings()
{
  using W = vtkHybridOutputWindow;
  CHECK(W::OneLine("  a\tb\n\nc  \r\n") == "a b c");
  CHECK(W::OneLine("") == "");
  CHECK(W::CleanVTKMessage("ERROR: In /x/vtkFoo.cxx, line 12\nvtkFoo (0x55d0): bad thing\n\n") ==
    "bad thing");
  CHECK(W::CleanVTKMessage("Warning: In a.cxx, line 3\nvtkBar (0x1): careful  now\n") == "careful now");
  CHECK(W::CleanVTKMessage("Generic Warning: In a.cxx, line 3\nsomething\n") == "something");
  CHECK(W::CleanVTKMessage("no header, no prefix") == "no header, no prefix");
  CHECK(W::CleanVTKMessage("a sentence (0x1): kept, the prefix is one word") ==
    "a sentence (0x1): kept, the prefix is one word");
  CHECK(W::CleanVTKMessage("ERROR: In a.cxx, line 3\n\n").empty());
  CHECK(W::CleanVTKMessage("").empty());
}
} // namespace

int main()
{
  TestCollects();
  TestThreads();
  TestStrings();
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "TestHybridOutputWindow: all checks passed\n";
  return EXIT_SUCCESS;
}
