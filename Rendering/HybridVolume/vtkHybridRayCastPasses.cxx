#include "vtkHybridRayCastPasses.h"

#include "vtkHybridPreIntegrationTable.h"
#include "vtkHybridRayTile.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolumeMapper.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

vtkStandardNewMacro(vtkHybridRayCastPasses);

// The GL objects of one tile of a frame: its packet index (a float texture of whole numbers),
// its spans (a buffer texture) and the fence after its slab pass.
struct vtkHybridRayCastPasses::TileSlot
{
  vtkNew<vtkTextureObject> Index;
  std::vector<float> IndexFloats; // the tile's packet index as uploaded
  vtkNew<vtkOpenGLBufferObject> SegmentBuffer;
  vtkNew<vtkTextureObject> Segments;
  GLsync Fence = nullptr;
  int Width = 0, Height = 0;
  int PacketSize = 1;

  void Release(vtkWindow* win)
  {
    this->Index->ReleaseGraphicsResources(win);
    this->Segments->ReleaseGraphicsResources(win);
    this->SegmentBuffer->ReleaseGraphicsResources();
    if (this->Fence)
    {
      glDeleteSync(this->Fence);
      this->Fence = nullptr;
    }
    this->Width = this->Height = 0;
  }
};

vtkHybridRayCastPasses::vtkHybridRayCastPasses()
  : PointBuffer(vtkSmartPointer<vtkOpenGLBufferObject>::New())
  , PointArray(vtkSmartPointer<vtkOpenGLVertexArrayObject>::New())
  , CoverBuffer(vtkSmartPointer<vtkOpenGLBufferObject>::New())
  , CoverArray(vtkSmartPointer<vtkOpenGLVertexArrayObject>::New())
{
}

// GL objects are released in ReleaseGraphicsResources (VTK calls it with the context current
// when a window goes away); a destructor has no context to delete them in.
vtkHybridRayCastPasses::~vtkHybridRayCastPasses() = default;

namespace
{
// Allocate (or resize) a viewport-sized RGBA float texture.
bool AllocateState(vtkTextureObject* tex, vtkOpenGLRenderWindow* win, int w, int h)
{
  tex->SetContext(win);
  if (static_cast<int>(tex->GetWidth()) == w && static_cast<int>(tex->GetHeight()) == h &&
    tex->GetHandle())
  {
    return true;
  }
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  // Linear: the composite pass interpolates resolved colours with one fetch (texelFetch, which
  // every other read uses, ignores the filter).
  tex->SetMinificationFilter(vtkTextureObject::Linear);
  tex->SetMagnificationFilter(vtkTextureObject::Linear);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetWrapT(vtkTextureObject::ClampToEdge);
  return tex->Allocate2D(w, h, 4, VTK_FLOAT);
}

bool AttachAndClear(vtkOpenGLFramebufferObject* fbo, vtkTextureObject* tex,
  vtkOpenGLRenderWindow* win, int w, int h, std::string& error)
{
  vtkOpenGLState* state = win->GetState();
  state->PushFramebufferBindings();
  fbo->SetContext(win);
  fbo->Bind();
  fbo->RemoveColorAttachments(1); // the texture may have been re-allocated (resize)
  fbo->AddColorAttachment(0, tex);
  fbo->ActivateDrawBuffers(1);
  bool ok = fbo->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  if (ok)
  {
    vtkOpenGLState::ScopedglViewport sv(state);
    vtkOpenGLState::ScopedglEnableDisable ss(state, GL_SCISSOR_TEST);
    vtkOpenGLState::ScopedglClearColor sc(state);
    state->vtkglDisable(GL_SCISSOR_TEST);
    state->vtkglViewport(0, 0, w, h);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
  }
  else
  {
    error = "the float render target is incomplete (no RGBA32F framebuffer support?)";
  }
  state->PopFramebufferBindings();
  return ok;
}

// The GL state of a pass that blends premultiplied color over what the window holds, within
// the window rectangle (x, y, w, h): no depth test or depth writes; everything restored when
// it goes out of scope.
class WindowBlendPass
{
public:
  WindowBlendPass(vtkOpenGLState* state, int x, int y, int w, int h)
    : BlendFunc(state)
    , Blend(state, GL_BLEND)
    , Depth(state, GL_DEPTH_TEST)
    , ScissorTest(state, GL_SCISSOR_TEST)
    , Scissor(state)
    , DepthMask(state)
  {
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglEnable(GL_SCISSOR_TEST);
    state->vtkglScissor(x, y, w, h);
  }
  WindowBlendPass(const WindowBlendPass&) = delete;
  WindowBlendPass& operator=(const WindowBlendPass&) = delete;

private:
  vtkOpenGLState::ScopedglBlendFuncSeparate BlendFunc;
  vtkOpenGLState::ScopedglEnableDisable Blend;
  vtkOpenGLState::ScopedglEnableDisable Depth;
  vtkOpenGLState::ScopedglEnableDisable ScissorTest;
  vtkOpenGLState::ScopedglScissor Scissor;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
};

// The GL state of a pass into one of our float framebuffers: bound for drawing, full viewport,
// no blending, no depth test, no scissor; everything restored when it goes out of scope.
class OffscreenPass
{
public:
  OffscreenPass(vtkOpenGLState* state, vtkOpenGLFramebufferObject* fbo, int w, int h)
    : State(state)
    , Viewport(state)
    , Scissor(state)
    , Blend(state, GL_BLEND)
    , Depth(state, GL_DEPTH_TEST)
    , ScissorTest(state, GL_SCISSOR_TEST)
  {
    state->PushFramebufferBindings();
    fbo->Bind();
    fbo->ActivateDrawBuffers(1);
    state->vtkglDisable(GL_BLEND);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDisable(GL_SCISSOR_TEST);
    state->vtkglViewport(0, 0, w, h);
  }
  ~OffscreenPass() { this->State->PopFramebufferBindings(); }
  OffscreenPass(const OffscreenPass&) = delete;
  OffscreenPass& operator=(const OffscreenPass&) = delete;

  /// Restrict the pass to (x0, y0, x1, y1).
  void Restrict(int x0, int y0, int x1, int y1)
  {
    this->State->vtkglEnable(GL_SCISSOR_TEST);
    this->State->vtkglScissor(x0, y0, x1 - x0, y1 - y0);
  }

private:
  vtkOpenGLState* State;
  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglScissor Scissor;
  vtkOpenGLState::ScopedglEnableDisable Blend;
  vtkOpenGLState::ScopedglEnableDisable Depth;
  vtkOpenGLState::ScopedglEnableDisable ScissorTest;
};

const char* GLErrorName(GLenum e)
{
  switch (e)
  {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error";
  }
}
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UseContext(vtkOpenGLRenderWindow* win)
{
  if (this->Context == win)
  {
    return true;
  }
  if (this->Context)
  {
    // Our objects live in another window's context: release them there, then rebuild here.
    vtkOpenGLRenderWindow* old = this->Context;
    old->MakeCurrent();
    this->ReleaseGraphicsResources(old);
    win->MakeCurrent();
  }
  else if (this->HasResources)
  {
    this->AbandonGraphicsResources(); // that context is gone, and its objects with it
  }
  this->Context = win;
  this->HasResources = true;
  this->Max3DSize = vtkTextureObject::GetMaximumTextureSize3D(win);
  this->MaxTextureSize = vtkTextureObject::GetMaximumTextureSize(win);
  GLint buffer = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &buffer);
  this->MaxTextureBufferSize = buffer;
  this->HasDebugLog = GLEW_KHR_debug || GLEW_VERSION_4_3;
  this->DebugOutputOurs = false;
  return true;
}

//------------------------------------------------------------------------------
int vtkHybridRayCastPasses::BeginErrorScope(vtkOpenGLRenderWindow* win)
{
  this->UseContext(win);
  // glGetError returns one recorded error a call; a context reports a handful at most (one per
  // error kind), so the bound only guards against a driver that never stops.
  int n = 0;
  while (n < 64 && glGetError() != GL_NO_ERROR)
  {
    ++n;
  }
  if (this->HasDebugLog && !this->DebugOutputOurs && !glIsEnabled(GL_DEBUG_OUTPUT))
  {
    // While it was off nothing was logged, but the log may still hold older messages: empty
    // it, so that a failed check quotes this frame's messages only.
    glEnable(GL_DEBUG_OUTPUT);
    this->DebugOutputOurs = true;
    GLint logged = 0;
    glGetIntegerv(GL_DEBUG_LOGGED_MESSAGES, &logged);
    for (GLint i = 0; i < logged && glGetDebugMessageLog(1, 0, nullptr, nullptr, nullptr,
                                      nullptr, nullptr, nullptr) > 0;
         ++i)
    {
    }
  }
  return n;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::EndErrorScope(vtkOpenGLRenderWindow* win)
{
  if (this->DebugOutputOurs && this->Context == win)
  {
    glDisable(GL_DEBUG_OUTPUT);
  }
  this->DebugOutputOurs = false;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::CheckGLErrors(const char* where)
{
  GLenum e = glGetError();
  if (e == GL_NO_ERROR)
  {
    return true;
  }
  std::ostringstream os;
  os << "OpenGL error in the " << where << ": " << GLErrorName(e) << " (0x" << std::hex << e
     << ")";
  while ((e = glGetError()) != GL_NO_ERROR)
  {
    os << ", " << GLErrorName(e);
  }
  if (this->DebugOutputOurs)
  {
    // The driver's words for it (KHR_debug's log), the errors among its messages, a few.
    GLint logged = 0, longest = 0;
    glGetIntegerv(GL_DEBUG_LOGGED_MESSAGES, &logged);
    glGetIntegerv(GL_MAX_DEBUG_MESSAGE_LENGTH, &longest);
    std::vector<GLchar> text(static_cast<size_t>(std::max(longest, 1)));
    int quoted = 0;
    for (GLint i = 0; i < logged; ++i)
    {
      GLenum type = 0;
      GLsizei length = 0;
      if (glGetDebugMessageLog(1, static_cast<GLsizei>(text.size()), nullptr, &type, nullptr,
            nullptr, &length, text.data()) == 0)
      {
        break;
      }
      if (type == GL_DEBUG_TYPE_ERROR && quoted < 3 && length > 1)
      {
        os << (quoted++ ? "; " : "; the driver: ") << std::string(text.data(), length - 1);
      }
    }
  }
  this->Error = os.str();
  return false;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadVolume(
  vtkOpenGLRenderWindow* win, const vtkHybridScalarVolume* volume, bool linear)
{
  this->Error.clear();
  this->UseContext(win);
  const int* dims = volume->GetDimensions();
  for (int a = 0; a < 3; ++a)
  {
    if (this->Max3DSize > 0 && dims[a] > this->Max3DSize)
    {
      this->Error = "volume dimension " + std::to_string(dims[a]) +
        " exceeds GL_MAX_3D_TEXTURE_SIZE (" + std::to_string(this->Max3DSize) + ")";
      return false;
    }
  }
  if (volume->GetBuildTime() != this->VolumeTime || !this->VolumeTexture->GetHandle())
  {
    this->VolumeTexture->ReleaseGraphicsResources(win);
    this->VolumeTexture->SetContext(win);
    this->VolumeTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->VolumeTexture->SetWrapT(vtkTextureObject::ClampToEdge);
    this->VolumeTexture->SetWrapR(vtkTextureObject::ClampToEdge);
    if (!this->VolumeTexture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, volume->GetGPUType(),
          const_cast<void*>(volume->GetGPUData())) ||
      !this->CheckGLErrors("volume upload"))
    {
      this->Error = "could not create the volume's 3D texture of " + std::to_string(dims[0]) +
        "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
        " voxels (out of GPU memory?)" + (this->Error.empty() ? "" : ": " + this->Error);
      this->VolumeTexture->ReleaseGraphicsResources(win);
      return false;
    }
    this->VolumeTime = volume->GetBuildTime();
    this->VolumeLinear = !linear; // force the filter update below
  }
  if (this->VolumeLinear != linear)
  {
    const int filter = linear ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
    this->VolumeTexture->SetMinificationFilter(filter);
    this->VolumeTexture->SetMagnificationFilter(filter);
    this->VolumeLinear = linear;
  }
  std::copy(dims, dims + 3, this->Dims);
  this->VolumeMap[0] = static_cast<float>(volume->GetGPUScale());
  this->VolumeMap[1] = static_cast<float>(volume->GetGPUBias());
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadTable(
  vtkOpenGLRenderWindow* win, vtkHybridTransferFunctionTable* table)
{
  this->UseContext(win);
  if (table->GetMTime() != this->TableTime || !this->TableTexture->GetHandle())
  {
    this->TableTexture->ReleaseGraphicsResources(win);
    this->TableTexture->SetContext(win);
    this->TableTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->TableTexture->SetWrapT(vtkTextureObject::ClampToEdge);
    // The nearest entry (vtkHybridTransferFunctionTable::SigmaAt does the same on the CPU): at
    // 4096 entries that is within half an entry of the linear look-up, and on llvmpipe a
    // filtered fetch costs about 7 % more of a frame (Documentation/numerics.md, "The table").
    this->TableTexture->SetMinificationFilter(vtkTextureObject::Nearest);
    this->TableTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
    if (!this->TableTexture->Create2DFromRaw(
          table->GetSize(), 1, 4, VTK_FLOAT, const_cast<float*>(table->GetTable())) ||
      !this->CheckGLErrors("transfer-function upload"))
    {
      this->Error = "could not create the transfer-function texture";
      return false;
    }
    this->TableTime = table->GetMTime();
  }
  this->TableMap[0] = table->GetScale();
  this->TableMap[1] = table->GetBias();
  this->TableSize = static_cast<float>(table->GetSize());
  this->UnitDistance = static_cast<float>(table->GetUnitDistance());
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadPreIntegrationTable(
  vtkOpenGLRenderWindow* win, vtkHybridPreIntegrationTable* table)
{
  this->UseContext(win);
  const int n = table->GetSize();
  if (this->MaxTextureSize > 0 && n > this->MaxTextureSize)
  {
    this->Error = "the pre-integration table size " + std::to_string(n) +
      " exceeds GL_MAX_TEXTURE_SIZE (" + std::to_string(this->MaxTextureSize) + ")";
    return false;
  }
  if (table->GetBuildTime() != this->PreIntegrationTime ||
    !this->PreIntegrationTexture->GetHandle())
  {
    vtkTextureObject* tex = this->PreIntegrationTexture;
    tex->ReleaseGraphicsResources(win);
    tex->SetContext(win);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    tex->SetMinificationFilter(vtkTextureObject::Linear);
    tex->SetMagnificationFilter(vtkTextureObject::Linear);
    if (!tex->Create2DFromRaw(n, n, 4, VTK_FLOAT, const_cast<float*>(table->GetTable())) ||
      !this->CheckGLErrors("pre-integration table upload"))
    {
      this->Error = "could not create the pre-integration texture (" + std::to_string(n) + "x" +
        std::to_string(n) + " RGBA floats)";
      return false;
    }
    this->PreIntegrationTime = table->GetBuildTime();
  }
  this->PreIntegrationScale = table->GetScale();
  this->PreIntegrationSize = static_cast<float>(n);
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::SetAverageRange(double lo, double hi, const double dataRange[2])
{
  this->AverageMap[0] = static_cast<float>(dataRange[1] - dataRange[0]);
  this->AverageMap[1] = static_cast<float>(dataRange[0]);
  this->AverageRange[0] = static_cast<float>(std::max(lo, -1e30));
  this->AverageRange[1] = static_cast<float>(std::min(hi, 1e30));
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::SetShading(
  vtkOpenGLRenderWindow* win, const vtkHybridShadingParameters& p)
{
  this->UseContext(win);
  this->Shading = p;
  if (!p.GradientTable.empty() &&
    (p.GradientTable != this->UploadedGradientTable || !this->GradientTableTexture->GetHandle()))
  {
    vtkTextureObject* tex = this->GradientTableTexture;
    tex->ReleaseGraphicsResources(win);
    tex->SetContext(win);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    tex->SetMinificationFilter(vtkTextureObject::Linear);
    tex->SetMagnificationFilter(vtkTextureObject::Linear);
    if (!tex->Create2DFromRaw(static_cast<unsigned int>(p.GradientTable.size()), 1, 1, VTK_FLOAT,
          const_cast<float*>(p.GradientTable.data())))
    {
      this->Error = "could not create the gradient-opacity texture";
      return false;
    }
    this->UploadedGradientTable = p.GradientTable;
  }
  return true;
}

//------------------------------------------------------------------------------
vtkOpenGLQuadHelper* vtkHybridRayCastPasses::ReadySlabProgram(
  vtkOpenGLRenderWindow* win, const vtkHybridShaderFeatures& f)
{
  // A few variants per frame at most (direct or not, unrolled or compensated for long rays):
  // kept until the frame's other features change.
  for (auto& entry : this->SlabPrograms)
  {
    if (entry.first == f)
    {
      return entry.second.get();
    }
  }
  std::string fs;
  if (!vtkHybridShaderComposer::FragmentShader(vtkHybridShaderComposer::SLAB, f, fs, this->Error))
  {
    return nullptr;
  }
  std::unique_ptr<vtkOpenGLQuadHelper> quad(new vtkOpenGLQuadHelper(win, nullptr, fs.c_str(), ""));
  if (!quad->Program)
  {
    this->Error = "the slab shader failed to compile (see the log above)";
    return nullptr;
  }
  this->Sources[SLAB] = fs;
  this->NoteProgram(fs);
  this->SlabPrograms.emplace_back(f, std::move(quad));
  return this->SlabPrograms.back().second.get();
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::SetIntegrationUniforms(vtkShaderProgram* p)
{
  this->VolumeTexture->Activate();
  this->TableTexture->Activate();
  p->SetUniformi("volumeTex", this->VolumeTexture->GetTextureUnit());
  p->SetUniformi("tableTex", this->TableTexture->GetTextureUnit());
  const float dims[3] = { static_cast<float>(this->Dims[0]), static_cast<float>(this->Dims[1]),
    static_cast<float>(this->Dims[2]) };
  p->SetUniform3f("volumeDims", dims);
  p->SetUniform2f("volumeMap", this->VolumeMap);
  const float coord[2][3] = { { 1.0f / dims[0], 1.0f / dims[1], 1.0f / dims[2] },
    { 0.5f / dims[0], 0.5f / dims[1], 0.5f / dims[2] } };
  p->SetUniform3fv("volumeCoord", 2, coord);
  const float n = this->TableSize;
  const float table[4] = { this->TableMap[0] / n, (this->TableMap[1] + 0.5f) / n, 0.5f / n,
    1.0f - 0.5f / n };
  p->SetUniform4f("tableCoord", table);
  const float fetchToTable[2] = { this->VolumeMap[0] * table[0],
    this->VolumeMap[1] * table[0] + table[1] };
  p->SetUniform2f("fetchToTable", fetchToTable);
  p->SetUniform2f("tableMap", this->TableMap);
  p->SetUniformf("tableSize", this->TableSize);
  p->SetUniformf("terminationDepth", this->TerminationDepth);
  p->SetUniformf("kahanOne", 1.0f);
  p->SetUniformi("slabSteps", this->SlabSteps);
  if (this->Features.BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    p->SetUniform2f("averageMap", this->AverageMap);
    p->SetUniform2f("averageRange", this->AverageRange);
  }
  if (this->Features.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return;
  }
  if (this->Features.PreIntegration)
  {
    this->PreIntegrationTexture->Activate();
    p->SetUniformi("preintTex", this->PreIntegrationTexture->GetTextureUnit());
    p->SetUniformf("preintScale", this->PreIntegrationScale);
    p->SetUniformf("preintSize", this->PreIntegrationSize);
  }
  vtkHybridShadingParameters& sh = this->Shading;
  if (this->Features.GradientOpacity)
  {
    this->GradientTableTexture->Activate();
    p->SetUniformi("gradientTableTex", this->GradientTableTexture->GetTextureUnit());
    p->SetUniformMatrix3x3("gradientToWorld", sh.GradientToWorld);
    p->SetUniform2f("gradientTableMap", sh.GradientTableMap);
    p->SetUniformf("gradientTableSize", static_cast<float>(sh.GradientTable.size()));
    p->SetUniformf("unitDistance", this->UnitDistance);
  }
  if (this->Features.Shading)
  {
    p->SetUniformMatrix3x3("gradientToView", sh.GradientToView);
    p->SetUniformMatrix3x3("indexToView", sh.IndexToView);
    p->SetUniformf("ambient", sh.Ambient);
    p->SetUniformf("diffuseCoefficient", sh.Diffuse);
    p->SetUniformf("specularCoefficient", sh.Specular);
    p->SetUniformf("specularPower", sh.SpecularPower);
    p->SetUniform3f("lightAmbient", sh.LightAmbient);
    p->SetUniformi("lightCount", sh.LightCount);
    p->SetUniformi("twoSidedLighting", sh.TwoSided);
    p->SetUniform3fv("lightDirection", 8, sh.LightDirection);
    p->SetUniform3fv("lightDiffuse", 8, sh.LightDiffuse);
    p->SetUniform3fv("lightSpecular", 8, sh.LightSpecular);
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::DeactivateIntegrationTextures()
{
  this->VolumeTexture->Deactivate();
  this->TableTexture->Deactivate();
  if (this->Features.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return;
  }
  if (this->Features.PreIntegration)
  {
    this->PreIntegrationTexture->Deactivate();
  }
  if (this->Features.GradientOpacity)
  {
    this->GradientTableTexture->Deactivate();
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::BeginFrame(vtkOpenGLRenderWindow* win, int width, int height,
  const vtkHybridShaderFeatures& features, float terminationDepth, int slabSteps,
  long long frameId)
{
  this->UseContext(win);
  this->Features = features;
  this->TerminationDepth = terminationDepth;
  this->SlabSteps = slabSteps;
  if (this->MaxTextureSize > 0 && (width > this->MaxTextureSize || height > this->MaxTextureSize))
  {
    this->Error = "the viewport " + std::to_string(width) + "x" + std::to_string(height) +
      " exceeds GL_MAX_TEXTURE_SIZE (" + std::to_string(this->MaxTextureSize) + ")";
    return false;
  }
  this->Timer->Begin(win, frameId);
  // Slab programs of other features than this frame's are not needed any more.
  vtkHybridShaderFeatures base = features;
  for (size_t k = 0; k < this->SlabPrograms.size();)
  {
    vtkHybridShaderFeatures g = this->SlabPrograms[k].first;
    g.Direct = base.Direct;
    g.Unroll = base.Unroll;
    g.Compensated = base.Compensated;
    if (g == base)
    {
      ++k;
    }
    else
    {
      this->SlabPrograms.erase(this->SlabPrograms.begin() + k);
    }
  }
  this->SlabFeaturesUsed.clear();
  this->SlabPixels = 0;
  this->SlabRectangles = 0;
  this->Width = width;
  this->Height = height;
  this->StateUsed = false;
  this->Resolved = false;
  return this->CheckGLErrors("frame set-up");
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UseState(vtkOpenGLRenderWindow* win)
{
  // The ray state texture, sized and cleared the first time a frame needs it.
  if (this->StateUsed)
  {
    return true;
  }
  if (!AllocateState(this->SlabTexture, win, this->Width, this->Height))
  {
    this->Error = "could not allocate the per-pixel ray state (" + std::to_string(this->Width) +
      "x" + std::to_string(this->Height) + " RGBA floats)";
    return false;
  }
  this->StateUsed = AttachAndClear(
    this->SlabFramebuffer, this->SlabTexture, win, this->Width, this->Height, this->Error);
  return this->StateUsed;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadTile(
  vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, int slot)
{
  while (static_cast<int>(this->Slots.size()) <= slot)
  {
    this->Slots.emplace_back(new TileSlot);
  }
  TileSlot& s = *this->Slots[slot];
  if (s.Fence)
  {
    glDeleteSync(s.Fence); // last frame's: done (the frame that used it has been composited)
    s.Fence = nullptr;
  }
  // A tile's spans fit the buffer texture and are numbered exactly by the index's floats.
  const vtkIdType texels = std::max<vtkIdType>(tile.GetNumberOfSpans(), 1);
  if (this->MaxTextureBufferSize > 0 && texels > this->MaxTextureBufferSize)
  {
    this->Error = "a tile has " + std::to_string(tile.GetNumberOfSpans()) +
      " ray spans, more than GL_MAX_TEXTURE_BUFFER_SIZE (" +
      std::to_string(this->MaxTextureBufferSize) + " texels) holds: lower the TileSize";
    return false;
  }
  if (texels > (vtkIdType(1) << 24))
  {
    this->Error = "a tile has " + std::to_string(tile.GetNumberOfSpans()) +
      " ray spans, more than the packet index numbers exactly (2^24): lower the TileSize";
    return false;
  }
  // Packet index: one RGBA texel a packet, its whole numbers as floats. A float texture, not an
  // integer one: software rasterizers fetch RGBA32F texels on their vectorized path and
  // RGBA32I ones texel by texel (Mesa's llvmpipe: the one fetch cost a tenth of a frame at a
  // few samples a ray). Every number is exact as a float: span indices and counts stay below
  // 2^24 (checked above) and the reference lambda is in units of 2^-24 of [0, 1]; a step bound
  // is only compared with the slab's steps (at most 2^20), so it is capped at 2^24.
  s.IndexFloats.resize(tile.Index.size());
  for (size_t i = 0; i < tile.Index.size(); ++i)
  {
    const int32_t v = tile.Index[i];
    s.IndexFloats[i] = static_cast<float>(
      i % vtkHybridRayTile::IndexComponents == 2 ? std::min(v, int32_t(1) << 24) : v);
  }
  vtkTextureObject* index = s.Index;
  if (s.Width != tile.PacketsX || s.Height != tile.PacketsY || !index->GetHandle())
  {
    index->ReleaseGraphicsResources(win);
    index->SetContext(win);
    index->SetInternalFormat(GL_RGBA32F);
    index->SetFormat(GL_RGBA);
    index->SetDataType(GL_FLOAT);
    index->SetMinificationFilter(vtkTextureObject::Nearest);
    index->SetMagnificationFilter(vtkTextureObject::Nearest);
    index->SetWrapS(vtkTextureObject::ClampToEdge);
    index->SetWrapT(vtkTextureObject::ClampToEdge);
    if (!index->Create2DFromRaw(tile.PacketsX, tile.PacketsY, vtkHybridRayTile::IndexComponents,
          VTK_FLOAT, s.IndexFloats.data()))
    {
      this->Error = "could not create a tile's packet index texture";
      return false;
    }
    s.Width = tile.PacketsX;
    s.Height = tile.PacketsY;
  }
  else
  {
    index->Bind();
    win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 1); // VTK's value; any row
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tile.PacketsX, tile.PacketsY, GL_RGBA, GL_FLOAT,
      s.IndexFloats.data());
  }
  s.PacketSize = tile.PacketSize;
  // Spans: a buffer texture of (lambda0, lambda1) floats.
  static const std::vector<float> none(2, 0.0f);
  if (!s.SegmentBuffer->Upload(tile.Spans.empty() ? none : tile.Spans,
        vtkOpenGLBufferObject::TextureBuffer))
  {
    this->Error = "could not upload a tile's ray spans";
    return false;
  }
  s.Segments->SetContext(win);
  if (!s.Segments->CreateTextureBuffer(
        static_cast<unsigned int>(texels), 2, VTK_FLOAT, s.SegmentBuffer))
  {
    this->Error = "could not create a tile's span buffer texture";
    return false;
  }
  return this->CheckGLErrors("tile upload");
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::SetRays(vtkOpenGLRenderWindow* win, const vtkHybridRayParameters& rays)
{
  this->Rays = rays;
  this->Rays.Depth = nullptr;
  if (!rays.Depth)
  {
    return true;
  }
  vtkTextureObject* tex = this->DepthTexture;
  tex->SetContext(win);
  if (static_cast<int>(tex->GetWidth()) != this->Width ||
    static_cast<int>(tex->GetHeight()) != this->Height || !tex->GetHandle())
  {
    tex->ReleaseGraphicsResources(win);
    tex->SetContext(win);
    tex->SetMinificationFilter(vtkTextureObject::Nearest);
    tex->SetMagnificationFilter(vtkTextureObject::Nearest);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    if (!tex->Create2DFromRaw(this->Width, this->Height, 1, VTK_FLOAT, const_cast<float*>(rays.Depth)))
    {
      this->Error = "could not create the opaque depth texture";
      return false;
    }
  }
  else
  {
    tex->Bind();
    win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 1); // VTK's value; any row
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, this->Width, this->Height, GL_RED, GL_FLOAT, rays.Depth);
  }
  return this->CheckGLErrors("depth upload");
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadOccupancy(vtkOpenGLRenderWindow* win, const int dims[3],
  double blockSize, const std::vector<uint8_t>& empty, vtkMTimeType time)
{
  this->BlockSize = static_cast<float>(blockSize);
  if (time == this->OccupancyTime && this->OccupancyTexture->GetHandle())
  {
    return true;
  }
  std::vector<uint8_t> occupied(empty.size());
  for (size_t i = 0; i < empty.size(); ++i)
  {
    occupied[i] = empty[i] ? 0 : 255;
  }
  vtkTextureObject* tex = this->OccupancyTexture;
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetMinificationFilter(vtkTextureObject::Nearest);
  tex->SetMagnificationFilter(vtkTextureObject::Nearest);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetWrapT(vtkTextureObject::ClampToEdge);
  tex->SetWrapR(vtkTextureObject::ClampToEdge);
  if (!tex->Create3DFromRaw(dims[0], dims[1], dims[2], 1, VTK_UNSIGNED_CHAR, occupied.data()))
  {
    this->Error = "could not create the macro-cell occupancy texture";
    return false;
  }
  std::copy(dims, dims + 3, this->OccupancyDims);
  this->OccupancyTime = time;
  return this->CheckGLErrors("occupancy upload");
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::SetRayUniforms(
  vtkShaderProgram* p, const vtkHybridRayTile* tile, int slot)
{
  const vtkHybridRayParameters& r = this->Rays;
  TileSlot& s = *this->Slots[slot];
  p->SetUniformMatrix4x4("ndcToIndex", const_cast<float*>(r.NDCToIndex));
  p->SetUniformMatrix3x3("indexToWorld", const_cast<float*>(r.IndexToWorld));
  const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
  p->SetUniform2f("viewSize", size);
  p->SetUniformf("sampleDistance", r.SampleDistance);
  p->SetUniform3f("boxMin", r.BoxMin);
  p->SetUniform3f("boxMax", r.BoxMax);
  // A pixel's packet by a shift (the packet edge is a power of two: vtkHybridRayGenerator).
  int shift = 0;
  while ((2 << shift) <= s.PacketSize)
  {
    ++shift;
  }
  p->SetUniformi("packetShift", shift);
  (void)tile;
  if (this->Features.Planes > 0)
  {
    p->SetUniform4fv("clipPlanes", this->Features.Planes,
      reinterpret_cast<const float(*)[4]>(r.Planes.data()));
  }
  if (this->Features.Depth)
  {
    this->DepthTexture->Activate();
    p->SetUniformi("depthTex", this->DepthTexture->GetTextureUnit());
  }
  if (this->Features.Trim)
  {
    this->OccupancyTexture->Activate();
    p->SetUniformi("occupancyTex", this->OccupancyTexture->GetTextureUnit());
    const float dims[3] = { static_cast<float>(this->OccupancyDims[0]),
      static_cast<float>(this->OccupancyDims[1]), static_cast<float>(this->OccupancyDims[2]) };
    p->SetUniform3f("gridDims", dims);
    p->SetUniformf("blockSize", this->BlockSize);
  }
  if (this->Features.Cropping)
  {
    p->SetUniform3f("cropLo", r.CropLo);
    p->SetUniform3f("cropHi", r.CropHi);
    p->SetUniformi("cropRegions", r.CropRegions);
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::DrawSlab(vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile,
  int slot, bool direct, const int viewportOrigin[2])
{
  if (!this->UploadTile(win, tile, slot))
  {
    return false;
  }
  direct = direct && this->Features.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND;
  // The program for this tile's rays: unrolled blocks or compensated sums only when its
  // longest ray needs them.
  vtkHybridShaderFeatures f = this->Features;
  const double steps = std::min(static_cast<double>(this->SlabSteps), tile.LongestRay);
  f.Direct = direct;
  f.Unroll = vtkHybridShaderComposer::UnrollFor(steps);
  f.Compensated = steps > vtkHybridShaderComposer::CompactSteps;
  vtkOpenGLQuadHelper* quad = this->ReadySlabProgram(win, f);
  const bool intoWindow = direct && !this->Resolved;
  if (!quad || (!intoWindow && !this->UseState(win)))
  {
    return false;
  }
  if (std::find(this->SlabFeaturesUsed.begin(), this->SlabFeaturesUsed.end(), f) ==
    this->SlabFeaturesUsed.end())
  {
    this->SlabFeaturesUsed.push_back(f);
  }
  TileSlot& s = *this->Slots[slot];
  auto draw = [&]() {
    win->GetShaderCache()->ReadyShaderProgram(quad->Program);
    vtkShaderProgram* p = quad->Program;
    this->SetIntegrationUniforms(p);
    this->SetRayUniforms(p, &tile, slot);
    s.Index->Activate();
    s.Segments->Activate();
    p->SetUniformi("packetTex", s.Index->GetTextureUnit());
    p->SetUniformi("spanTex", s.Segments->GetTextureUnit());
    const int origin[2] = { tile.X0, tile.Y0 };
    p->SetUniform2i("tileOrigin", origin);
    this->DrawCover(quad, tile);
    s.Index->Deactivate();
    s.Segments->Deactivate();
    if (this->Features.Depth)
    {
      this->DepthTexture->Deactivate();
    }
    if (this->Features.Trim)
    {
      this->OccupancyTexture->Deactivate();
    }
    this->DeactivateIntegrationTextures();
  };
  if (intoWindow)
  {
    // Premultiplied color over what the window holds, in the renderer's viewport.
    WindowBlendPass pass(win->GetState(), viewportOrigin[0] + tile.X0,
      viewportOrigin[1] + tile.Y0, tile.Width, tile.Height);
    draw();
  }
  else
  {
    // The ray state, or (resolved) the final premultiplied colours, into the state texture.
    OffscreenPass pass(win->GetState(), this->SlabFramebuffer, this->Width, this->Height);
    pass.Restrict(tile.X0, tile.Y0, tile.X0 + tile.Width, tile.Y0 + tile.Height);
    draw();
  }
  s.Fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush(); // let the GPU start on this tile while the CPU goes on
  return this->CheckGLErrors(direct ? "direct slab pass" : "slab pass");
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::DrawCover(vtkOpenGLQuadHelper* quad, const vtkHybridRayTile& tile)
{
  // Only the rectangles around the packets with rays are rasterized (vtkHybridTileCover: bands
  // of rows where they cost less than the whole tile); the whole tile is the quad helper's one
  // quad, and so is any tile whose rectangles cannot be drawn (the same image, only slower).
  // The statistics count what was rasterized.
  this->Cover.Build(tile);
  auto wholeTile = [&]() {
    quad->Render();
    this->SlabPixels += static_cast<long long>(tile.Width) * tile.Height;
    this->SlabRectangles += 1;
  };
  if (this->Cover.IsWholeTile())
  {
    wholeTile();
    return;
  }
  const int vertices = this->Cover.Triangles(this->Width, this->Height, this->CoverVertices);
  if (vertices == 0)
  {
    return;
  }
  vtkShaderProgram* p = quad->Program;
  if (!this->CoverBuffer->Upload(this->CoverVertices, vtkOpenGLBufferObject::ArrayBuffer))
  {
    wholeTile();
    return;
  }
  this->CoverArray->Bind();
  if (this->CoverArrayProgram != p)
  {
    // The quad helper's vertex shader: ndCoordIn (x, y; z 0, w 1) and texCoordIn.
    this->CoverArray->ReleaseGraphicsResources();
    this->CoverArray->Bind();
    if (!this->CoverArray->AddAttributeArray(
          p, this->CoverBuffer, "ndCoordIn", 0, 4 * sizeof(float), VTK_FLOAT, 2, false) ||
      !this->CoverArray->AddAttributeArray(p, this->CoverBuffer, "texCoordIn",
        2 * sizeof(float), 4 * sizeof(float), VTK_FLOAT, 2, false))
    {
      this->CoverArray->Release();
      this->CoverArray->ReleaseGraphicsResources();
      this->CoverArrayProgram = nullptr;
      wholeTile();
      return;
    }
    this->CoverArrayProgram = p;
  }
  glDrawArrays(GL_TRIANGLES, 0, vertices);
  this->CoverArray->Release();
  this->SlabPixels += this->Cover.GetPixels();
  this->SlabRectangles += static_cast<int>(this->Cover.GetRects().size());
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::WriteResolvedTile(
  vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, const std::vector<float>& rgba)
{
  if (!this->Resolved)
  {
    this->Error = "colours computed on the CPU need the resolved ray state";
    return false;
  }
  if (rgba.size() != 4 * static_cast<size_t>(tile.Width) * tile.Height || tile.X0 < 0 ||
    tile.Y0 < 0 || tile.X0 + tile.Width > this->Width || tile.Y0 + tile.Height > this->Height)
  {
    this->Error = "a tile of CPU colours does not fit the ray grid";
    return false;
  }
  if (!this->UseState(win))
  {
    return false;
  }
  this->SlabTexture->Bind();
  win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, 1); // VTK's value; RGBA float rows need no more
  glTexSubImage2D(GL_TEXTURE_2D, 0, tile.X0, tile.Y0, tile.Width, tile.Height, GL_RGBA, GL_FLOAT,
    rgba.data());
  return this->CheckGLErrors("CPU colour upload");
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::IsSlabFinished(int slot)
{
  if (slot < 0 || slot >= static_cast<int>(this->Slots.size()) || !this->Slots[slot]->Fence)
  {
    return true;
  }
  const GLenum r = glClientWaitSync(this->Slots[slot]->Fence, 0, 0);
  return r == GL_ALREADY_SIGNALED || r == GL_CONDITION_SATISFIED;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::NoteProgram(const std::string& fragmentSource)
{
  if (this->BuiltSources.insert(std::hash<std::string>()(fragmentSource)).second)
  {
    ++this->ProgramsBuilt;
  }
}

//------------------------------------------------------------------------------
vtkShaderProgram* vtkHybridRayCastPasses::ReadyHoleProgram(
  vtkOpenGLRenderWindow* win, bool pixels, int unroll, bool compensated)
{
  vtkHybridShaderFeatures f = this->Features;
  f.Unroll = unroll;
  f.HolePixels = pixels;
  f.Compensated = compensated;
  std::string fs;
  if (!vtkHybridShaderComposer::FragmentShader(vtkHybridShaderComposer::HOLE, f, fs, this->Error))
  {
    return nullptr;
  }
  this->Sources[HOLE] = fs;
  vtkShaderProgram* p = nullptr;
  if (pixels)
  {
    if (!this->HoleQuad || this->HoleFeatures != f)
    {
      this->HoleQuad.reset(new vtkOpenGLQuadHelper(win, nullptr, fs.c_str(), ""));
      this->HoleFeatures = f;
      this->NoteProgram(fs);
    }
    p = this->HoleQuad->Program;
    if (p)
    {
      win->GetShaderCache()->ReadyShaderProgram(p);
    }
  }
  else
  {
    const std::string vs = vtkHybridShaderComposer::HoleVertexShader();
    p = win->GetShaderCache()->ReadyShaderProgram(vs.c_str(), fs.c_str(), "");
    this->NoteProgram(fs);
  }
  if (!p)
  {
    this->Error = "the hole-filling shader failed to compile (see the log above)";
    this->HoleQuad.reset();
  }
  return p;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::DrawHoles(vtkOpenGLRenderWindow* win,
  const std::vector<vtkHybridHoleDraw>& draws, const std::vector<float>& points, bool pixels,
  int unroll, bool compensated)
{
  if (!AllocateState(this->HoleTexture, win, this->Width, this->Height))
  {
    this->Error = "could not allocate the hole state texture";
    return false;
  }
  if (!AttachAndClear(
        this->HoleFramebuffer, this->HoleTexture, win, this->Width, this->Height, this->Error))
  {
    return false;
  }
  if (draws.empty())
  {
    return true;
  }
  vtkShaderProgram* p = this->ReadyHoleProgram(win, pixels, unroll, compensated);
  if (!p)
  {
    return false;
  }
  if (!pixels)
  {
    if (!this->PointBuffer->Upload(points, vtkOpenGLBufferObject::ArrayBuffer))
    {
      this->Error = "could not upload the hole points";
      return false;
    }
    this->PointArray->Bind();
    if (this->PointArrayProgram != p)
    {
      this->PointArray->ReleaseGraphicsResources();
      this->PointArray->Bind();
      if (!this->PointArray->AddAttributeArray(
            p, this->PointBuffer, "holePixel", 0, 2 * sizeof(float), VTK_FLOAT, 2, false))
      {
        this->Error = "could not bind the hole points";
        this->PointArray->Release();
        return false;
      }
      this->PointArrayProgram = p;
    }
  }

  {
    OffscreenPass pass(win->GetState(), this->HoleFramebuffer, this->Width, this->Height);
    this->SetIntegrationUniforms(p);
    this->SlabTexture->Activate();
    p->SetUniformi("slabTex", this->SlabTexture->GetTextureUnit());
    for (const vtkHybridHoleDraw& d : draws)
    {
      TileSlot& s = *this->Slots[d.Slot];
      this->SetRayUniforms(p, nullptr, d.Slot);
      s.Index->Activate();
      s.Segments->Activate();
      p->SetUniformi("packetTex", s.Index->GetTextureUnit());
      p->SetUniformi("spanTex", s.Segments->GetTextureUnit());
      const int origin[2] = { d.Rect[0], d.Rect[1] };
      p->SetUniform2i("tileOrigin", origin);
      if (pixels)
      {
        pass.Restrict(d.Rect[0], d.Rect[1], d.Rect[2], d.Rect[3]);
        this->HoleQuad->Render();
      }
      else
      {
        glDrawArrays(GL_POINTS, d.FirstPoint, d.Points);
      }
      s.Index->Deactivate();
      s.Segments->Deactivate();
    }
    if (!pixels)
    {
      this->PointArray->Release();
    }
    if (this->Features.Depth)
    {
      this->DepthTexture->Deactivate();
    }
    if (this->Features.Trim)
    {
      this->OccupancyTexture->Deactivate();
    }
    this->SlabTexture->Deactivate();
    this->DeactivateIntegrationTextures();
  }
  return this->CheckGLErrors("hole-filling pass");
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::Composite(vtkOpenGLRenderWindow* win, const int viewportOrigin[2],
  const int viewportSize[2], const int rect[4], bool holes, float filterWeight)
{
  // The composite shader depends on the blend mode, the hole state, the filter, the upsampling
  // and the resolved state only (the composer reads nothing else for it): a change of a slab
  // feature (span trimming while the governor explores it, jittering, ...) keeps the program.
  vtkHybridShaderFeatures f;
  f.BlendMode = this->Features.BlendMode;
  f.Holes = holes;
  f.Filter = filterWeight > 0.0f && f.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND;
  f.Upsample = viewportSize[0] != this->Width || viewportSize[1] != this->Height;
  f.Resolved = this->Resolved && f.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND && !holes;
  const int which =
    (holes ? 1 : 0) + (f.Filter ? 2 : 0) + (f.Upsample ? 4 : 0) + (f.Resolved ? 8 : 0);
  std::unique_ptr<vtkOpenGLQuadHelper>& quad = this->CompositeQuad[which];
  if (!quad || this->CompositeFeatures[which] != f)
  {
    quad.reset();
    std::string fs;
    if (!vtkHybridShaderComposer::FragmentShader(vtkHybridShaderComposer::COMPOSITE, f, fs,
          this->Error))
    {
      return false;
    }
    quad.reset(new vtkOpenGLQuadHelper(win, nullptr, fs.c_str(), ""));
    if (!quad->Program)
    {
      this->Error = "the composite shader failed to compile (see the log above)";
      quad.reset();
      return false;
    }
    this->CompositeFeatures[which] = f;
    this->CompositeSources[which] = fs;
    this->NoteProgram(fs);
  }
  this->CompositeUsed = which;
  // The filter and the bilinear upsampling reach one ray beyond the rays' rectangle; in
  // pixels, ray i covers [i, i + 1) * viewport / grid.
  const int grow = (f.Filter || f.Upsample) ? 1 : 0;
  const double sx = static_cast<double>(viewportSize[0]) / this->Width;
  const double sy = static_cast<double>(viewportSize[1]) / this->Height;
  const int x0 = std::max(static_cast<int>(std::floor((rect[0] - grow) * sx)), 0);
  const int y0 = std::max(static_cast<int>(std::floor((rect[1] - grow) * sy)), 0);
  const int x1 = std::min(static_cast<int>(std::ceil((rect[2] + grow) * sx)), viewportSize[0]);
  const int y1 = std::min(static_cast<int>(std::ceil((rect[3] + grow) * sy)), viewportSize[1]);
  WindowBlendPass pass(
    win->GetState(), viewportOrigin[0] + x0, viewportOrigin[1] + y0, x1 - x0, y1 - y0);

  win->GetShaderCache()->ReadyShaderProgram(quad->Program);
  vtkShaderProgram* p = quad->Program;
  this->SlabTexture->Activate();
  p->SetUniformi("slabTex", this->SlabTexture->GetTextureUnit());
  const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
  p->SetUniform2f("raySize", size);
  if (f.Filter)
  {
    p->SetUniformf("filterWeight", filterWeight);
  }
  if (holes)
  {
    this->HoleTexture->Activate();
    p->SetUniformi("holeTex", this->HoleTexture->GetTextureUnit());
  }
  if (this->Features.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    this->TableTexture->Activate();
    p->SetUniformi("tableTex", this->TableTexture->GetTextureUnit());
    p->SetUniform2f("tableMap", this->TableMap);
    p->SetUniformf("tableSize", this->TableSize);
    p->SetUniformf("unitDistance", this->UnitDistance);
  }
  quad->Render();
  this->SlabTexture->Deactivate();
  if (holes)
  {
    this->HoleTexture->Deactivate();
  }
  if (this->Features.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    this->TableTexture->Deactivate();
  }
  return this->CheckGLErrors("composite pass");
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::EndFrame(vtkOpenGLRenderWindow* win)
{
  this->Timer->End(win);
}

//------------------------------------------------------------------------------
std::vector<vtkHybridFrameTimer::Measurement> vtkHybridRayCastPasses::PollFrameTimes(
  vtkOpenGLRenderWindow* win)
{
  if (this->Context != win)
  {
    return {};
  }
  return this->Timer->Poll(win);
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::Finish(vtkOpenGLRenderWindow*)
{
  glFinish();
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::Flush(vtkOpenGLRenderWindow*)
{
  glFlush();
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::ReadDepth(
  vtkOpenGLRenderWindow* win, int x0, int y0, int w, int h, std::vector<float>& depth)
{
  depth.resize(static_cast<size_t>(w) * h);
  vtkOpenGLState* state = win->GetState();
  GLint samples = 0;
  glGetIntegerv(GL_SAMPLES, &samples);
  if (samples > 0)
  {
    // A multisampled target: VTK's read-back resolves it first.
    vtkOpenGLState::ScopedglEnableDisable ss(state, GL_SCISSOR_TEST);
    win->GetZbufferData(x0, y0, x0 + w - 1, y0 + h - 1, depth.data());
  }
  else
  {
    // Whatever framebuffer the opaque pass drew into (a render pass's, or the window's).
    GLint drawFbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFbo);
    state->PushReadFramebufferBinding();
    glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo);
    // One float a pixel: rows need pack alignment 1 (VTK's own value) for any width.
    state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x0, y0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    state->PopReadFramebufferBinding();
  }
  return this->CheckGLErrors("depth read-back");
}

//------------------------------------------------------------------------------
std::vector<float> vtkHybridRayCastPasses::ReadSlabState(vtkOpenGLRenderWindow* win)
{
  std::vector<float> out(4 * static_cast<size_t>(this->Width) * this->Height, 0.0f);
  if (!this->StateUsed)
  {
    return out; // every tile went straight to the window this frame
  }
  vtkOpenGLState* state = win->GetState();
  state->PushFramebufferBindings();
  this->SlabFramebuffer->Bind(GL_READ_FRAMEBUFFER);
  this->SlabFramebuffer->ActivateReadBuffer(0);
  glReadPixels(0, 0, this->Width, this->Height, GL_RGBA, GL_FLOAT, out.data());
  state->PopFramebufferBindings();
  return out;
}

//------------------------------------------------------------------------------
std::string vtkHybridRayCastPasses::GetRendererName(vtkOpenGLRenderWindow* win)
{
  this->UseContext(win);
  std::string name;
  for (GLenum e : { GL_VENDOR, GL_RENDERER, GL_VERSION })
  {
    const GLubyte* s = glGetString(e);
    name += (name.empty() ? "" : " | ") + std::string(s ? reinterpret_cast<const char*>(s) : "?");
  }
  return name;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::IsSoftwareRenderer(const std::string& name)
{
  for (const char* cpu : { "llvmpipe", "softpipe", "SwiftShader" })
  {
    if (name.find(cpu) != std::string::npos)
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
const std::string& vtkHybridRayCastPasses::GetShaderSource(int pass) const
{
  static const std::string none;
  if (pass == COMPOSITE)
  {
    return this->CompositeUsed >= 0 ? this->CompositeSources[this->CompositeUsed] : none;
  }
  return pass == SLAB || pass == HOLE ? this->Sources[pass] : none;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::ReleaseGraphicsResources(vtkWindow* win)
{
  if (this->Context && this->Context != win)
  {
    return; // our objects live in another window's context
  }
  vtkOpenGLRenderWindow* context = vtkOpenGLRenderWindow::SafeDownCast(win);
  this->SlabPrograms.clear();
  this->BuiltSources.clear(); // a new context compiles them again
  this->HoleQuad.reset();
  for (auto& quad : this->CompositeQuad)
  {
    quad.reset();
  }
  this->PointArrayProgram = nullptr;
  this->PointArray->ReleaseGraphicsResources();
  this->PointBuffer->ReleaseGraphicsResources();
  this->CoverArrayProgram = nullptr;
  this->CoverArray->ReleaseGraphicsResources();
  this->CoverBuffer->ReleaseGraphicsResources();
  for (auto& slot : this->Slots)
  {
    slot->Release(win);
  }
  this->Slots.clear();
  this->SlabFramebuffer->ReleaseGraphicsResources(win);
  this->HoleFramebuffer->ReleaseGraphicsResources(win);
  this->VolumeTexture->ReleaseGraphicsResources(win);
  this->TableTexture->ReleaseGraphicsResources(win);
  this->PreIntegrationTexture->ReleaseGraphicsResources(win);
  this->GradientTableTexture->ReleaseGraphicsResources(win);
  this->DepthTexture->ReleaseGraphicsResources(win);
  this->OccupancyTexture->ReleaseGraphicsResources(win);
  this->OccupancyTime = 0;
  this->UploadedGradientTable.clear();
  this->SlabTexture->ReleaseGraphicsResources(win);
  this->HoleTexture->ReleaseGraphicsResources(win);
  this->Timer->ReleaseGraphicsResources(context);
  this->VolumeTime = 0;
  this->TableTime = 0;
  this->PreIntegrationTime = 0;
  this->Width = this->Height = 0;
  this->Context = nullptr;
  this->HasResources = false;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::AbandonGraphicsResources()
{
  // VTK released the textures, framebuffers and programs with their window; what is left holds
  // handles of a context that no longer exists.
  for (auto& slot : this->Slots)
  {
    slot->Fence = nullptr;
    this->AbandonedSlots.push_back(std::move(slot));
  }
  this->Slots.clear();
  this->Abandoned.push_back(this->PointBuffer);
  this->Abandoned.push_back(this->PointArray);
  this->PointBuffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
  this->PointArray = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
  this->PointArrayProgram = nullptr;
  this->Abandoned.push_back(this->CoverBuffer);
  this->Abandoned.push_back(this->CoverArray);
  this->CoverBuffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
  this->CoverArray = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
  this->CoverArrayProgram = nullptr;
  this->SlabPrograms.clear();
  this->BuiltSources.clear(); // a new context compiles them again
  this->HoleQuad.reset();
  for (auto& quad : this->CompositeQuad)
  {
    quad.reset();
  }
  this->Timer->AbandonGraphicsResources();
  this->VolumeTime = this->TableTime = this->PreIntegrationTime = this->OccupancyTime = 0;
  this->UploadedGradientTable.clear();
  this->Width = this->Height = 0;
  this->HasResources = false;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Width << " x " << this->Height << "\n";
  os << indent << "TerminationDepth: " << this->TerminationDepth << "\n";
  os << indent << "SlabSteps: " << this->SlabSteps << "\n";
  os << indent << "Max3DSize: " << this->Max3DSize << "\n";
  os << indent << "MaxTextureBufferSize: " << this->MaxTextureBufferSize << "\n";
  os << indent << "TileSlots: " << this->Slots.size() << "\n";
}
