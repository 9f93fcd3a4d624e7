#pragma once
// RawVector<T>: a std::vector whose resize() leaves trivial elements uninitialised. For the
// big scratch arrays that a parallel pass fills completely: value-initialising them would be
// a serial pass of its own that touches (and page-faults) every byte first.
#include <memory>
#include <vector>

namespace pd
{

template <class T> struct DefaultInitAllocator : std::allocator<T>
{
    template <class U> struct rebind
    {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U> DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    template <class U> void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U))
    {
        ::new (static_cast<void*>(p)) U; // default-initialised: no zeroing for trivial types
    }
    template <class U, class... Args> void construct(U* p, Args&&... args)
    {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T> using RawVector = std::vector<T, DefaultInitAllocator<T>>;

} // namespace pd
