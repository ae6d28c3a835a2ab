// The joint vocabulary's data (skeletons/maps) and how names compare: every shipped map loads, no
// map names one joint for two canonical joints, the sides mirror each other, and names compare
// without namespace, case or separators.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "huecap/io/name_map.hpp"

using namespace huecap;

TEST(NameMapData, NamesCompareWithoutNamespaceCaseOrSeparators) {
    EXPECT_EQ(joint_name_key("mixamorig:Left_Up-Leg"), "leftupleg");
    EXPECT_EQ(joint_name_key("Armature|Hips"), "hips");
    EXPECT_EQ(joint_name_key("Take 1:Armature|L.Thigh"), "lthigh");
    EXPECT_EQ(joint_name_key("spine_01"), "spine01");
    EXPECT_EQ(joint_name_key("HIPS"), joint_name_key("hips"));
    EXPECT_EQ(joint_name_key("Thigh L"), joint_name_key("thigh_l"));
    EXPECT_EQ(joint_name_key("name:"), "");
}

TEST(NameMapData, EveryShippedMapIsConsistent) {
    const auto& maps = shipped_name_maps();
    ASSERT_GE(maps.size(), 9u);
    EXPECT_EQ(&shipped_name_maps(), &maps) << "read once per folder";
    for (const NameMap& m : maps) {
        SCOPED_TRACE(m.name);
        // One spelling means one canonical joint within a scheme.
        std::map<std::string, std::string> owner;
        for (const auto& [canonical, names] : m.joints)
            for (const std::string& n : names) {
                const auto [it, fresh] = owner.emplace(joint_name_key(n), canonical);
                EXPECT_TRUE(fresh || it->second == canonical)
                    << n << " is both " << it->second << " and " << canonical;
            }
        // Whatever a map says of one side it says of the other.
        for (const auto& [canonical, names] : m.joints) {
            if (canonical.rfind("l_", 0) != 0) continue;
            const auto other = m.joints.find("r_" + canonical.substr(2));
            ASSERT_NE(other, m.joints.end()) << canonical << " without its right side";
            EXPECT_EQ(other->second.size(), names.size()) << canonical;
        }
        for (const auto& [canonical, names] : m.joints) {
            if (canonical.rfind("r_", 0) == 0) {
                EXPECT_TRUE(m.joints.count("l_" + canonical.substr(2))) << canonical;
            }
        }
    }
}
