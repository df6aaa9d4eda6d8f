typedef int hs_unused;
