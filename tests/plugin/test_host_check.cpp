// The host-compatibility decision, on hand-made host descriptions.
#include "host_check.h"

#include <gtest/gtest.h>

using lbfs::HostInfo;

namespace {
HostInfo debian_host()
{
  HostInfo h;
  h.version = 20210929;
  h.has_exceptions = 0;
  h.bigint = 8;
  h.tagint = 4;
  h.imageint = 4;
  return h;
}
}    // namespace

TEST(HostCheck, VersionDateToNumber)
{
  EXPECT_EQ(lbfs::version_date_to_number("29 Sep 2021"), 20210929);
  EXPECT_EQ(lbfs::version_date_to_number("2 Aug 2023"), 20230802);
  EXPECT_EQ(lbfs::version_date_to_number("1 Jan 2000"), 20000101);
  EXPECT_EQ(lbfs::version_date_to_number("garbage"), 0);
  EXPECT_EQ(lbfs::version_date_to_number("29 Foo 2021"), 0);
  EXPECT_EQ(lbfs::version_date_to_number(nullptr), 0);
}

TEST(HostCheck, IdenticalBuildIsAccepted)
{
  EXPECT_EQ(lbfs::host_mismatch(debian_host(), debian_host()), "");
}

TEST(HostCheck, EachMismatchIsNamed)
{
  HostInfo h = debian_host();
  h.version = 20230802;
  EXPECT_NE(lbfs::host_mismatch(h, debian_host()).find("loaded into LAMMPS version 20230802"),
            std::string::npos);

  h = debian_host();
  h.has_exceptions = 1;
  const std::string exc = lbfs::host_mismatch(h, debian_host());
  EXPECT_NE(exc.find("without -DLAMMPS_EXCEPTIONS but the host LAMMPS was built with"),
            std::string::npos);

  h = debian_host();
  h.tagint = 8;    // BIGBIG host
  h.imageint = 8;
  EXPECT_NE(lbfs::host_mismatch(h, debian_host()).find("integer sizes differ"), std::string::npos);

  h.version = 1;
  h.has_exceptions = 1;
  const std::string all = lbfs::host_mismatch(h, debian_host());
  EXPECT_NE(all.find("version"), std::string::npos);
  EXPECT_NE(all.find("EXCEPTIONS"), std::string::npos);
  EXPECT_NE(all.find("integer sizes"), std::string::npos);
}
