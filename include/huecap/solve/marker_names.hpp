#pragma once
// Marker labels compared the way a person reads them. Capture software and labs spell one marker
// many ways: "LKNE", "L_KNE", "l knee", "Knee_L", "KneeLeft", "Left.Knee", "genou gauche",
// "Male:LKNE", "Skeleton_LKnee". A marker set names each marker once (plus its aliases); file
// labels and set names are both reduced to a key and compared by key.
//
// The key: subject prefix ("Male:") removed, accents folded to ASCII, the label split into
// words at separators (space _ . - /) and case changes ("KneeLeft", "KNELeft", "LThigh"); a word that names a side
// (l, left, gauche, links, izq, izquierda, sinistra / r, right, droite, droit, rechts, der,
// derecha, destra) is removed and becomes a leading "l" or "r"; the remaining words are lower
// case and concatenated. So "L_IAS", "LIAS" and "ias l" share the key "lias", "r knee 1" is
// "rknee1" and "KneeLeft" is "lknee".
#include <string>
#include <vector>

namespace huecap {

std::string marker_name_key(const std::string& label);

// Keys for every label of one file, with a prefix that every labelled one shares and that ends
// in '_' or ':' removed first ("Skeleton_Hip1", "Skeleton_LThigh2" -> "hip1", "lthigh2").
// Unlabelled points ("*12") get an empty key.
std::vector<std::string> marker_name_keys(const std::vector<std::string>& labels);

}  // namespace huecap
