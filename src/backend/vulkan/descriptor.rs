//! Descriptor sets from growable pools, freed one by one when their owner goes away (through
//! the garbage queue). The device holds the allocator and names what it hands out.

use ash::vk;

use crate::error::{Result, VkResultExt};

/// Sets per pool, and descriptors of each kind per pool.
const SETS_PER_POOL: u32 = 256;

/// Hands out descriptor sets, adding a pool when the current ones are full.
#[derive(Default)]
pub struct DescriptorAllocator {
    pools: Vec<vk::DescriptorPool>,
}

/// A set and the pool it came from (needed to free it).
#[derive(Debug, Clone, Copy)]
pub struct PooledSet {
    /// The set.
    pub set: vk::DescriptorSet,
    /// Its pool.
    pub pool: vk::DescriptorPool,
}

impl DescriptorAllocator {
    /// Allocates a set of `layout` (`name` names it in errors). Also returns the pool it
    /// added, with its index, when the current ones were full.
    pub fn allocate(
        &mut self,
        device: &ash::Device,
        layout: vk::DescriptorSetLayout,
        name: &str,
    ) -> Result<(PooledSet, Option<(vk::DescriptorPool, usize)>)> {
        if let Some(&pool) = self.pools.last() {
            if let Ok(set) = allocate_from(device, pool, layout) {
                return Ok((PooledSet { set, pool }, None));
            }
        }
        let sizes = [
            vk::DescriptorPoolSize { ty: vk::DescriptorType::UNIFORM_BUFFER, descriptor_count: SETS_PER_POOL * 2 },
            vk::DescriptorPoolSize { ty: vk::DescriptorType::STORAGE_BUFFER, descriptor_count: SETS_PER_POOL },
            // A material set holds five maps, and most sets are materials.
            vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: SETS_PER_POOL * 5 },
        ];
        let info = vk::DescriptorPoolCreateInfo::default()
            .flags(vk::DescriptorPoolCreateFlags::FREE_DESCRIPTOR_SET)
            .max_sets(SETS_PER_POOL)
            .pool_sizes(&sizes);
        // SAFETY: valid create info.
        let pool = unsafe { device.create_descriptor_pool(&info, None) }.vk("vkCreateDescriptorPool", name)?;
        self.pools.push(pool);
        let set = allocate_from(device, pool, layout).vk("vkAllocateDescriptorSets", name)?;
        Ok((PooledSet { set, pool }, Some((pool, self.pools.len() - 1))))
    }

    /// Destroys every pool (and so every set).
    ///
    /// # Safety
    /// No set may be in use.
    pub unsafe fn destroy(&mut self, device: &ash::Device) {
        for pool in self.pools.drain(..) {
            unsafe { device.destroy_descriptor_pool(pool, None) };
        }
    }
}

fn allocate_from(
    device: &ash::Device,
    pool: vk::DescriptorPool,
    layout: vk::DescriptorSetLayout,
) -> std::result::Result<vk::DescriptorSet, vk::Result> {
    let layouts = [layout];
    let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
    // SAFETY: valid pool and layout.
    unsafe { device.allocate_descriptor_sets(&info) }.map(|sets| sets[0])
}

/// Creates a set layout from `(binding, type, stages)` triples (`name` names it in errors).
pub fn create_set_layout(
    device: &ash::Device,
    name: &str,
    bindings: &[(u32, vk::DescriptorType, vk::ShaderStageFlags)],
) -> Result<vk::DescriptorSetLayout> {
    let list: Vec<_> = bindings
        .iter()
        .map(|&(binding, ty, stages)| {
            vk::DescriptorSetLayoutBinding::default().binding(binding).descriptor_type(ty).descriptor_count(1).stage_flags(stages)
        })
        .collect();
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&list);
    // SAFETY: valid create info.
    unsafe { device.create_descriptor_set_layout(&info, None) }.vk("vkCreateDescriptorSetLayout", name)
}
