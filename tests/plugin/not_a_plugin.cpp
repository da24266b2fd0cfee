// A loadable shared object without lammpsplugin_init.
extern "C" int lbfs_test_not_a_plugin()
{
  return 42;
}
