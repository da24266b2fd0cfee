// A plugin that cannot be dlopen'ed with RTLD_NOW: it needs a symbol nothing defines.
extern "C" void lbfs_test_symbol_that_does_not_exist();
extern "C" void lammpsplugin_init(void *, void *, void *)
{
  lbfs_test_symbol_that_does_not_exist();
}
