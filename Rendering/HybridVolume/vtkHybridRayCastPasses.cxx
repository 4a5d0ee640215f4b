#include "vtkHybridRayCastPasses.h"

#include "vtkHybridRayTile.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLError.h"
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

vtkStandardNewMacro(vtkHybridRayCastPasses);

vtkHybridRayCastPasses::vtkHybridRayCastPasses() = default;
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
  tex->SetMinificationFilter(vtkTextureObject::Nearest);
  tex->SetMagnificationFilter(vtkTextureObject::Nearest);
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
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadVolume(
  vtkOpenGLRenderWindow* win, const vtkHybridScalarVolume* volume, bool linear)
{
  this->Error.clear();
  this->Max3DSize = vtkTextureObject::GetMaximumTextureSize3D(win);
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
  if (volume->GetBuildTime() != this->VolumeTime || !this->VolumeTexture->GetHandle() ||
    this->VolumeTexture->GetContext() != win)
  {
    this->VolumeTexture->ReleaseGraphicsResources(win);
    this->VolumeTexture->SetContext(win);
    this->VolumeTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->VolumeTexture->SetWrapT(vtkTextureObject::ClampToEdge);
    this->VolumeTexture->SetWrapR(vtkTextureObject::ClampToEdge);
    if (!this->VolumeTexture->Create3DFromRaw(dims[0], dims[1], dims[2], 1, VTK_FLOAT,
          const_cast<float*>(volume->GetData())))
    {
      this->Error = "could not create the volume's 3D texture (out of GPU memory?)";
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
  return true;
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::UploadTable(
  vtkOpenGLRenderWindow* win, vtkHybridTransferFunctionTable* table)
{
  if (table->GetMTime() != this->TableTime || !this->TableTexture->GetHandle() ||
    this->TableTexture->GetContext() != win)
  {
    this->TableTexture->ReleaseGraphicsResources(win);
    this->TableTexture->SetContext(win);
    this->TableTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->TableTexture->SetWrapT(vtkTextureObject::ClampToEdge);
    this->TableTexture->SetMinificationFilter(vtkTextureObject::Linear);
    this->TableTexture->SetMagnificationFilter(vtkTextureObject::Linear);
    if (!this->TableTexture->Create2DFromRaw(
          table->GetSize(), 1, 4, VTK_FLOAT, const_cast<float*>(table->GetTable())))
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
void vtkHybridRayCastPasses::SetAverageRange(double lo, double hi, const double dataRange[2])
{
  this->AverageMap[0] = static_cast<float>(dataRange[1] - dataRange[0]);
  this->AverageMap[1] = static_cast<float>(dataRange[0]);
  this->AverageRange[0] = static_cast<float>(std::max(lo, -1e30));
  this->AverageRange[1] = static_cast<float>(std::min(hi, 1e30));
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::SetShading(
  vtkOpenGLRenderWindow* win, const vtkHybridShadingParameters& p)
{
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
    tex->Create2DFromRaw(static_cast<unsigned int>(p.GradientTable.size()), 1, 1, VTK_FLOAT,
      const_cast<float*>(p.GradientTable.data()));
    this->UploadedGradientTable = p.GradientTable;
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::ReadyPrograms(vtkOpenGLRenderWindow* win)
{
  if (this->ProgramsReady && this->ProgramFeatures == this->Features && this->SlabQuad)
  {
    return true;
  }
  std::string slab, error;
  if (!vtkHybridShaderComposer::FragmentShader(
        vtkHybridShaderComposer::SLAB, this->Features, slab, error))
  {
    this->Error = error;
    return false;
  }
  this->SlabQuad.reset(new vtkOpenGLQuadHelper(win, nullptr, slab.c_str(), ""));
  this->CompositeQuad[0].reset();
  this->CompositeQuad[1].reset();
  if (!this->SlabQuad->Program)
  {
    this->Error = "the slab shader failed to compile (see the log above)";
    this->SlabQuad.reset();
    return false;
  }
  this->ProgramFeatures = this->Features;
  this->ProgramsReady = true;
  return true;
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
  p->SetUniform2f("tableMap", this->TableMap);
  p->SetUniformf("tableSize", this->TableSize);
  p->SetUniformf("terminationDepth", this->TerminationDepth);
  p->SetUniformf("kahanOne", 1.0f);
  if (this->Features.BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    p->SetUniform2f("averageMap", this->AverageMap);
    p->SetUniform2f("averageRange", this->AverageRange);
  }
  if (this->Features.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return;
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
  if (this->Features.GradientOpacity &&
    this->Features.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND)
  {
    this->GradientTableTexture->Deactivate();
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::BeginFrame(vtkOpenGLRenderWindow* win, int width, int height,
  const vtkHybridShaderFeatures& features, float terminationDepth)
{
  this->Features = features;
  this->TerminationDepth = terminationDepth;
  if (!this->ReadyPrograms(win))
  {
    return false;
  }
  this->Width = width;
  this->Height = height;
  if (!AllocateState(this->SlabTexture, win, width, height))
  {
    this->Error = "could not allocate the per-pixel ray textures";
    return false;
  }
  return AttachAndClear(this->SlabFramebuffer, this->SlabTexture, win, width, height, this->Error);
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::DrawSlab(
  vtkOpenGLRenderWindow* win, const vtkHybridRayTile& tile, int slot, int tileSize)
{
  vtkOpenGLState* state = win->GetState();
  while (static_cast<int>(this->TileTextures.size()) < 2 * (slot + 1))
  {
    this->TileTextures.push_back(vtkSmartPointer<vtkTextureObject>::New());
  }
  vtkTextureObject* entry = this->TileTextures[2 * slot];
  vtkTextureObject* direction = this->TileTextures[2 * slot + 1];
  for (vtkTextureObject* tex : { entry, direction })
  {
    if (!AllocateState(tex, win, tileSize, tileSize))
    {
      this->Error = "could not allocate the tile ray textures";
      return;
    }
    // (Rows of RGBA or RG floats are multiples of 8 bytes: right under any pack/unpack
    // alignment, so the mapper leaves GL's pixel-store state as VTK set it.)
    tex->Bind();
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tile.Width, tile.Height, GL_RGBA, GL_FLOAT,
      (tex == entry ? tile.Entry : tile.Direction).data());
  }

  {
    OffscreenPass pass(state, this->SlabFramebuffer, this->Width, this->Height);
    pass.Restrict(tile.X0, tile.Y0, tile.X0 + tile.Width, tile.Y0 + tile.Height);
    win->GetShaderCache()->ReadyShaderProgram(this->SlabQuad->Program);
    vtkShaderProgram* p = this->SlabQuad->Program;
    this->SetIntegrationUniforms(p);
    entry->Activate();
    direction->Activate();
    p->SetUniformi("entryTex", entry->GetTextureUnit());
    p->SetUniformi("directionTex", direction->GetTextureUnit());
    const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
    p->SetUniform2f("viewSize", size);
    const int origin[2] = { tile.X0, tile.Y0 };
    p->SetUniform2i("tileOrigin", origin);
    this->SlabQuad->Render();
    entry->Deactivate();
    direction->Deactivate();
    this->DeactivateIntegrationTextures();
  }
  glFlush(); // let the GPU start on this tile while the CPU goes on
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::DrawHoles(vtkOpenGLRenderWindow* win,
  const std::vector<float>& points, const std::vector<float>& segments, bool pixels,
  const std::vector<int>& rects, int unroll)
{
  if (!AllocateState(this->HoleTexture, win, this->Width, this->Height) ||
    !AttachAndClear(this->HoleFramebuffer, this->HoleTexture, win, this->Width, this->Height,
      this->Error))
  {
    return;
  }
  if (points.empty())
  {
    return;
  }
  vtkHybridShaderFeatures f = this->Features;
  f.HolePixels = pixels;
  f.Unroll = unroll;
  std::string fs;
  if (!vtkHybridShaderComposer::FragmentShader(vtkHybridShaderComposer::HOLE, f, fs, this->Error))
  {
    return;
  }
  vtkShaderProgram* p = nullptr;
  if (pixels)
  {
    if (!this->HoleQuad || this->HoleQuadFeatures != f)
    {
      this->HoleQuad.reset(new vtkOpenGLQuadHelper(win, nullptr, fs.c_str(), ""));
      this->HoleQuadFeatures = f;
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
  }
  if (!p)
  {
    this->Error = "the hole-filling shader failed to compile";
    this->HoleQuad.reset();
    return;
  }

  this->SegmentBuffer->Upload(segments, vtkOpenGLBufferObject::TextureBuffer);
  this->SegmentTexture->SetContext(win);
  this->SegmentTexture->CreateTextureBuffer(
    static_cast<unsigned int>(segments.size() / 4), 4, VTK_FLOAT, this->SegmentBuffer);

  if (pixels)
  {
    // (first segment, count) per pixel of the viewport; zero count: no hole.
    this->HoleIndex.assign(2 * static_cast<size_t>(this->Width) * this->Height, 0.0f);
    for (size_t i = 0; i + 3 < points.size(); i += 4)
    {
      const size_t pix = static_cast<size_t>(points[i + 1]) * this->Width +
        static_cast<size_t>(points[i]);
      this->HoleIndex[2 * pix] = points[i + 2];
      this->HoleIndex[2 * pix + 1] = points[i + 3];
    }
    vtkTextureObject* tex = this->HoleIndexTexture;
    tex->SetContext(win);
    if (static_cast<int>(tex->GetWidth()) != this->Width ||
      static_cast<int>(tex->GetHeight()) != this->Height || !tex->GetHandle())
    {
      tex->ReleaseGraphicsResources(win);
      tex->SetContext(win);
      tex->SetMinificationFilter(vtkTextureObject::Nearest);
      tex->SetMagnificationFilter(vtkTextureObject::Nearest);
      tex->Create2DFromRaw(this->Width, this->Height, 2, VTK_FLOAT, this->HoleIndex.data());
    }
    else
    {
      tex->Bind();
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, this->Width, this->Height, GL_RG, GL_FLOAT,
        this->HoleIndex.data());
    }
  }
  else
  {
    this->PointBuffer->Upload(points, vtkOpenGLBufferObject::ArrayBuffer);
    this->PointArray->Bind();
    if (this->PointArrayProgram != p)
    {
      this->PointArray->ReleaseGraphicsResources();
      this->PointArray->Bind();
      if (!this->PointArray->AddAttributeArray(
            p, this->PointBuffer, "holeVertex", 0, 4 * sizeof(float), VTK_FLOAT, 4, false))
      {
        this->Error = "could not bind the hole points";
        this->PointArray->Release();
        return;
      }
      this->PointArrayProgram = p;
    }
  }

  vtkOpenGLState* state = win->GetState();
  {
    OffscreenPass pass(state, this->HoleFramebuffer, this->Width, this->Height);
    this->SetIntegrationUniforms(p);
    this->SlabTexture->Activate();
    this->SegmentTexture->Activate();
    p->SetUniformi("slabTex", this->SlabTexture->GetTextureUnit());
    p->SetUniformi("segmentTex", this->SegmentTexture->GetTextureUnit());
    const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
    p->SetUniform2f("viewSize", size);
    if (pixels)
    {
      this->HoleIndexTexture->Activate();
      p->SetUniformi("holeIndexTex", this->HoleIndexTexture->GetTextureUnit());
      for (size_t r = 0; r + 3 < rects.size(); r += 4)
      {
        pass.Restrict(rects[r], rects[r + 1], rects[r + 2], rects[r + 3]);
        this->HoleQuad->Render();
      }
      this->HoleIndexTexture->Deactivate();
    }
    else
    {
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(points.size() / 4));
      this->PointArray->Release();
    }
    this->SlabTexture->Deactivate();
    this->SegmentTexture->Deactivate();
    this->DeactivateIntegrationTextures();
  }
}

//------------------------------------------------------------------------------
bool vtkHybridRayCastPasses::Composite(
  vtkOpenGLRenderWindow* win, const int viewportOrigin[2], const int rect[4], bool holes)
{
  std::unique_ptr<vtkOpenGLQuadHelper>& quad = this->CompositeQuad[holes ? 1 : 0];
  if (!quad)
  {
    vtkHybridShaderFeatures f = this->Features;
    f.Holes = holes;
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
  }
  vtkOpenGLState* state = win->GetState();
  vtkOpenGLState::ScopedglBlendFuncSeparate sbf(state);
  vtkOpenGLState::ScopedglEnableDisable sb(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable sd(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable ss(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglScissor ssc(state);
  vtkOpenGLState::ScopedglDepthMask sdm(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_SCISSOR_TEST);
  state->vtkglScissor(viewportOrigin[0] + rect[0], viewportOrigin[1] + rect[1],
    rect[2] - rect[0], rect[3] - rect[1]);

  win->GetShaderCache()->ReadyShaderProgram(quad->Program);
  vtkShaderProgram* p = quad->Program;
  this->SlabTexture->Activate();
  p->SetUniformi("slabTex", this->SlabTexture->GetTextureUnit());
  const float size[2] = { static_cast<float>(this->Width), static_cast<float>(this->Height) };
  p->SetUniform2f("viewSize", size);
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
  return true;
}

//------------------------------------------------------------------------------
std::vector<float> vtkHybridRayCastPasses::ReadSlabState(vtkOpenGLRenderWindow* win)
{
  std::vector<float> out(4 * static_cast<size_t>(this->Width) * this->Height);
  vtkOpenGLState* state = win->GetState();
  state->PushFramebufferBindings();
  this->SlabFramebuffer->Bind(GL_READ_FRAMEBUFFER);
  this->SlabFramebuffer->ActivateReadBuffer(0);
  glReadPixels(0, 0, this->Width, this->Height, GL_RGBA, GL_FLOAT, out.data());
  state->PopFramebufferBindings();
  return out;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::ReleaseGraphicsResources(vtkWindow* win)
{
  this->SlabQuad.reset();
  this->HoleQuad.reset();
  this->HoleIndexTexture->ReleaseGraphicsResources(win);
  this->CompositeQuad[0].reset();
  this->CompositeQuad[1].reset();
  this->ProgramsReady = false;
  this->PointArrayProgram = nullptr;
  this->PointArray->ReleaseGraphicsResources();
  this->PointBuffer->ReleaseGraphicsResources();
  this->SegmentTexture->ReleaseGraphicsResources(win);
  this->SegmentBuffer->ReleaseGraphicsResources();
  this->SlabFramebuffer->ReleaseGraphicsResources(win);
  this->HoleFramebuffer->ReleaseGraphicsResources(win);
  this->VolumeTexture->ReleaseGraphicsResources(win);
  this->TableTexture->ReleaseGraphicsResources(win);
  this->GradientTableTexture->ReleaseGraphicsResources(win);
  this->UploadedGradientTable.clear();
  for (vtkTextureObject* tex : this->TileTextures)
  {
    tex->ReleaseGraphicsResources(win);
  }
  this->TileTextures.clear();
  this->SlabTexture->ReleaseGraphicsResources(win);
  this->HoleTexture->ReleaseGraphicsResources(win);
  this->VolumeTime = 0;
  this->TableTime = 0;
  this->Width = this->Height = 0;
}

//------------------------------------------------------------------------------
void vtkHybridRayCastPasses::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Width << " x " << this->Height << "\n";
  os << indent << "TerminationDepth: " << this->TerminationDepth << "\n";
  os << indent << "Max3DSize: " << this->Max3DSize << "\n";
}
