// Known-recursive sample for the call-graph checker's self-test (must be reported).
namespace sample {
int odd(int n);
int even(int n) { return n == 0 ? 1 : odd(n - 1); }
int odd(int n) { return n == 0 ? 0 : even(n - 1); }
int depth(int n) { return n <= 0 ? 0 : 1 + depth(n - 1); }
}  // namespace sample
int sample_entry(int n) { return sample::even(n) + sample::depth(n); }
