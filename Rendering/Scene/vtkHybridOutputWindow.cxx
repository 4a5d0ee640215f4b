#include "vtkHybridOutputWindow.h"

#include "vtkLogger.h"
#include "vtkObjectFactory.h"

#include <iostream>
#include <sstream>

vtkStandardNewMacro(vtkHybridOutputWindow);

//------------------------------------------------------------------------------
vtkHybridOutputWindow::vtkHybridOutputWindow()
  : Verbose(false)
{
}

//------------------------------------------------------------------------------
vtkHybridOutputWindow::~vtkHybridOutputWindow() = default;

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::DisplayText(const char* text)
{
  if (!text)
  {
    return;
  }
  {
    std::lock_guard<std::mutex> guard(this->Lock);
    this->Text += text;
    this->Text += "\n";
  }
  if (this->Verbose)
  {
    std::cerr << text;
  }
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::DisplayErrorText(const char* text)
{
  // Classified here, not from GetCurrentMessageType() in DisplayText: vtkOutputWindow keeps the
  // current type in one member, which threads reporting at once overwrite.
  const std::string line = vtkHybridOutputWindow::CleanVTKMessage(text ? text : "");
  if (!line.empty())
  {
    std::lock_guard<std::mutex> guard(this->Lock);
    this->Errors.push_back(line);
  }
  this->Superclass::DisplayErrorText(text);
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::Install()
{
  vtkOutputWindow::SetInstance(this);
  if (!this->Verbose)
  {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::Uninstall()
{
  if (vtkOutputWindow::GetInstance() == this)
  {
    vtkOutputWindow::SetInstance(nullptr);
  }
}

//------------------------------------------------------------------------------
int vtkHybridOutputWindow::GetNumberOfErrors()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  return static_cast<int>(this->Errors.size());
}

//------------------------------------------------------------------------------
const char* vtkHybridOutputWindow::GetError(int index)
{
  std::lock_guard<std::mutex> guard(this->Lock);
  if (index < 0 || index >= static_cast<int>(this->Errors.size()))
  {
    return "";
  }
  return this->Errors[index].c_str();
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::ClearErrors()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  this->Errors.clear();
}

//------------------------------------------------------------------------------
const char* vtkHybridOutputWindow::GetText()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  return this->Text.c_str();
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::ClearText()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  this->Text.clear();
}

//------------------------------------------------------------------------------
std::string vtkHybridOutputWindow::OneLine(std::string text)
{
  for (char& c : text)
  {
    if (c == '\n' || c == '\r' || c == '\t')
    {
      c = ' ';
    }
  }
  // Collapse runs of blanks and trim.
  std::string out;
  for (char c : text)
  {
    if (c == ' ' && (out.empty() || out.back() == ' '))
    {
      continue;
    }
    out += c;
  }
  while (!out.empty() && out.back() == ' ')
  {
    out.pop_back();
  }
  return out;
}

//------------------------------------------------------------------------------
std::string vtkHybridOutputWindow::CleanVTKMessage(const std::string& raw)
{
  std::istringstream lines(raw);
  std::string line;
  while (std::getline(lines, line))
  {
    if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
      line.rfind("Generic Warning: In ", 0) == 0)
    {
      continue;
    }
    line = vtkHybridOutputWindow::OneLine(line);
    if (line.empty())
    {
      continue;
    }
    const size_t paren = line.find(" (0x");
    const size_t close = line.find("): ");
    if (paren != std::string::npos && close != std::string::npos && paren < close &&
      line.find(' ') == paren)
    {
      line = line.substr(close + 3);
    }
    return vtkHybridOutputWindow::OneLine(line);
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkHybridOutputWindow::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  std::lock_guard<std::mutex> guard(this->Lock);
  os << indent << "Verbose: " << (this->Verbose ? "true" : "false") << "\n";
  os << indent << "Errors: " << this->Errors.size() << "\n";
  for (const std::string& error : this->Errors)
  {
    os << indent.GetNextIndent() << error << "\n";
  }
  os << indent << "Text: " << this->Text.size() << " characters\n";
}
