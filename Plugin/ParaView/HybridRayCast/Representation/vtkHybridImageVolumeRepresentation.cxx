#include "vtkHybridImageVolumeRepresentation.h"

#include "vtkHybridGPUVolumeRayCastMapper.h"
#include "vtkHybridVolumeRayCastMapper.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkHybridImageVolumeRepresentation);

//------------------------------------------------------------------------------
vtkHybridImageVolumeRepresentation::vtkHybridImageVolumeRepresentation()
{
  // The superclass made its default mapper; this representation's is the hybrid-backed one.
  this->VolumeMapper = this->HybridVolumeMapper.Get();
}

vtkHybridImageVolumeRepresentation::~vtkHybridImageVolumeRepresentation() = default;

//------------------------------------------------------------------------------
vtkHybridGPUVolumeRayCastMapper* vtkHybridImageVolumeRepresentation::GetHybridVolumeMapper()
{
  return this->HybridVolumeMapper;
}

//------------------------------------------------------------------------------
void vtkHybridImageVolumeRepresentation::SetSlabSteps(int steps)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetSlabSteps(steps);
}

int vtkHybridImageVolumeRepresentation::GetSlabSteps()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetSlabSteps();
}

void vtkHybridImageVolumeRepresentation::SetTileSize(int size)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetTileSize(size);
}

int vtkHybridImageVolumeRepresentation::GetTileSize()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetTileSize();
}

void vtkHybridImageVolumeRepresentation::SetAutoBalance(bool on)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetAutoBalance(on);
}

bool vtkHybridImageVolumeRepresentation::GetAutoBalance()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetAutoBalance();
}

void vtkHybridImageVolumeRepresentation::SetHolePrediction(bool on)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetHolePrediction(on);
}

bool vtkHybridImageVolumeRepresentation::GetHolePrediction()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetHolePrediction();
}

void vtkHybridImageVolumeRepresentation::SetAdaptiveStages(bool on)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetAdaptiveStages(on);
}

bool vtkHybridImageVolumeRepresentation::GetAdaptiveStages()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetAdaptiveStages();
}

void vtkHybridImageVolumeRepresentation::SetReconstructionFilter(int mode)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetReconstructionFilter(mode);
}

int vtkHybridImageVolumeRepresentation::GetReconstructionFilter()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetReconstructionFilter();
}

void vtkHybridImageVolumeRepresentation::SetReconstructionFilterWeight(double weight)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetReconstructionFilterWeight(weight);
}

double vtkHybridImageVolumeRepresentation::GetReconstructionFilterWeight()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetReconstructionFilterWeight();
}

void vtkHybridImageVolumeRepresentation::SetCPUCompositing(int mode)
{
  this->HybridVolumeMapper->GetHybridMapper()->SetCPUCompositing(mode);
}

int vtkHybridImageVolumeRepresentation::GetCPUCompositing()
{
  return this->HybridVolumeMapper->GetHybridMapper()->GetCPUCompositing();
}

//------------------------------------------------------------------------------
const char* vtkHybridImageVolumeRepresentation::GetFrameStatisticsJSON()
{
  this->FrameStatistics = this->HybridVolumeMapper->GetFrameStatisticsJSON();
  return this->FrameStatistics.c_str();
}

//------------------------------------------------------------------------------
void vtkHybridImageVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HybridVolumeMapper:\n";
  this->HybridVolumeMapper->PrintSelf(os, indent.GetNextIndent());
}
