// The catalogue of special designs (issue 10), shared by the tests of the slice engine
// (test_special_designs.cpp) and of the classification over L1 (test_design_consistency.cpp).
#pragma once
#include <iterator>

namespace cuspidal_test {

enum class SpecialClass { Similar, MirrorSimilar, Congruent, MirrorCongruent, Collinear, CollinearFlat };

struct CatalogueDesign {
  SpecialClass kind;
  const char* spec;
};

// Forty-one designs of the special classes (issue 10), with rational coordinates: right
// triangles 3-4-5 and 5-12-13, the 13-14-15 triangle, isosceles 6-5-5 and 8-5-5, at several
// scales and both orientations; collinear bases with proper and with flat platforms.
const CatalogueDesign kCatalogue[] = {
    {SpecialClass::Similar, "20,64/5,48/5,5,3,4"},          {SpecialClass::Similar, "10,32/5,24/5,5,3,4"},
    {SpecialClass::Similar, "15/2,24/5,18/5,5,3,4"},        {SpecialClass::Similar, "26,288/13,120/13,13,5,12"},
    {SpecialClass::Similar, "12,6,8,6,5,5"},                {SpecialClass::Similar, "16,8,6,8,5,5"},
    {SpecialClass::Similar, "28,18,24,14,13,15"},           {SpecialClass::Similar, "21,27/2,18,14,13,15"},
    {SpecialClass::Similar, "9,9/2,6,6,5,5"},               {SpecialClass::Similar, "13/2,72/13,30/13,13,5,12"},
    {SpecialClass::MirrorSimilar, "20,64/5,-48/5,5,3,4"},   {SpecialClass::MirrorSimilar, "10,32/5,-24/5,5,3,4"},
    {SpecialClass::MirrorSimilar, "26,288/13,-120/13,13,5,12"}, {SpecialClass::MirrorSimilar, "12,6,-8,6,5,5"},
    {SpecialClass::MirrorSimilar, "28,18,-24,14,13,15"},    {SpecialClass::MirrorSimilar, "16,8,-6,8,5,5"},
    {SpecialClass::Congruent, "5,16/5,12/5,5,3,4"},         {SpecialClass::Congruent, "6,3,4,6,5,5"},
    {SpecialClass::Congruent, "13,144/13,60/13,13,5,12"},   {SpecialClass::Congruent, "14,9,12,14,13,15"},
    {SpecialClass::Congruent, "4,0,3,4,5,3"},               {SpecialClass::Congruent, "8,4,3,8,5,5"},
    {SpecialClass::MirrorCongruent, "5,16/5,-12/5,5,3,4"},  {SpecialClass::MirrorCongruent, "6,3,-4,6,5,5"},
    {SpecialClass::MirrorCongruent, "13,144/13,-60/13,13,5,12"}, {SpecialClass::MirrorCongruent, "14,9,-12,14,13,15"},
    {SpecialClass::MirrorCongruent, "8,4,-3,8,5,5"},
    {SpecialClass::Collinear, "12,5,0,6,4,5"},              {SpecialClass::Collinear, "10,-3,0,5,4,4"},
    {SpecialClass::Collinear, "12,15,0,6,4,5"},             {SpecialClass::Collinear, "15,7,0,9,8,6"},
    {SpecialClass::Collinear, "8,3,0,4,3,2"},               {SpecialClass::Collinear, "20,-5,0,7,5,6"},
    {SpecialClass::CollinearFlat, "12,5,0,6,4,2"},          {SpecialClass::CollinearFlat, "12,15,0,7,4,3"},
    {SpecialClass::CollinearFlat, "10,-3,0,5,2,3"},         {SpecialClass::CollinearFlat, "9,4,0,9,4,5"},
    {SpecialClass::CollinearFlat, "20,8,0,3,1,2"},          {SpecialClass::CollinearFlat, "6,2,0,4,1,3"},
    {SpecialClass::CollinearFlat, "10,4,0,5,3,2"},          {SpecialClass::CollinearFlat, "7,3,0,2,5,3"},
};

static_assert(std::size(kCatalogue) >= 40, "issue 10 asks for at least forty special designs");

}  // namespace cuspidal_test
